#include "purkinje/cerebellar/granule_classes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace purkinje::cerebellar {
namespace {

// Classes a joint may hold before its classes of equal state and input are merged.
constexpr std::size_t kMinCanonicalLimit = 64;
// A re-keying or merging pass meets tens of keys, rarely thousands: it starts in a table that
// stays in L1 (24 kB) and moves to the worst-case one (768 kB at full size) when half full.
constexpr std::size_t kSmallTableSlots = 1024;

std::uint64_t pair_key(float g, float f) noexcept {
  return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(g)) << 32) | std::bit_cast<std::uint32_t>(f);
}

// The M x M pair values of one joint from its per-fibre means and factors (AMPA mean, exp
// factor), in the reference's expressions: adds and multiplies only, so the vector clones
// (AVX-512, AVX2, baseline; x86-64) give the same bits as the scalar loop.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)  // TSan cannot run ifunc resolvers
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void tabulate_joint(std::size_t M, double leak, const double* __restrict mean, const double* __restrict factor,
                    float* __restrict g_ab, float* __restrict f_ab, float* __restrict g_cd,
                    float* __restrict f_cd) noexcept {
  for (std::size_t x = 0; x < M; ++x)
    for (std::size_t y = 0; y < M; ++y) {
      const std::size_t k = x * M + y;
      g_ab[k] = static_cast<float>(mean[x] + mean[M + y]);
      f_ab[k] = static_cast<float>(leak * factor[x] * factor[M + y]);
      g_cd[k] = static_cast<float>(mean[2 * M + x] + mean[3 * M + y]);
      f_cd[k] = static_cast<float>(factor[2 * M + x] * factor[3 * M + y]);
    }
}

// True when a row's values differ (bitwise) from those of its group's first row: an old
// group split. No early exit, so the clones check 8 or 16 rows per instruction.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)  // TSan cannot run ifunc resolvers
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
bool any_row_left_its_group(std::size_t n, const float* __restrict g, const float* __restrict f,
                            const std::uint32_t* __restrict first_row) noexcept {
  std::uint32_t diff = 0;
  for (std::size_t k = 0; k < n; ++k)
    diff |= (std::bit_cast<std::uint32_t>(g[k]) ^ std::bit_cast<std::uint32_t>(g[first_row[k]])) |
            (std::bit_cast<std::uint32_t>(f[k]) ^ std::bit_cast<std::uint32_t>(f[first_row[k]]));
  return diff != 0;
}

std::size_t slot_hash(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

}  // namespace

GranuleClasses::GranuleClasses(const NetworkShape& shape, const LifStepper& granule, double mf_gc_ns)
    : shape_(shape), granule_(granule), mf_gc_ns_(mf_gc_ns) {
  m_ = shape.mf_per_variable;
  mm_ = m_ * m_;
  cells_per_joint_ = mm_ * mm_;
  leak_ = std::exp(-granule.dt_ms * granule.p.gl_ns / granule.p.c_pf);
  const std::size_t pairs = shape.joints * mm_, n_gc = shape.gc_count();
  trace_ns_.assign(shape.mf_count(), 0.0);
  for (auto* v : {&g_ab_, &f_ab_, &g_cd_, &f_cd_}) v->assign(pairs, 0.0f);
  for (auto* v : {&row_group_, &prev_row_group_, &col_group_, &prev_col_group_, &row_first_, &prev_row_first_,
                  &col_first_, &prev_col_first_})
    v->assign(pairs, 0);
  row_groups_.assign(shape.joints, 1);
  col_groups_.assign(shape.joints, 1);
  row_moves_.assign(pairs, 0);
  col_moves_.assign(pairs, 0);
  row_first_row_.assign(pairs, 0);
  col_first_row_.assign(pairs, 0);
  scratch_keys_.assign(mm_, 0);
  scratch_row_keys_.assign(mm_, 0);
  std::size_t group_table = 16;
  while (group_table < 2 * mm_) group_table *= 2;
  group_slots_.assign(group_table, GroupSlot{});
  group_mask_ = group_table - 1;
  cand_.assign(mm_ * kCandidates, Candidate{});
  cand_len_.assign(mm_, 0);
  stay_.assign(mm_, 0);

  // Every non-empty class holds a cell: at most one class per cell, plus one being made.
  const std::size_t capacity = n_gc + shape.joints;
  v_mv_.assign(capacity, 0.0f);
  refractory_.assign(capacity, 0);
  for (auto* v : {&rep_ab_, &rep_cd_, &count_, &live_pos_, &free_}) v->assign(capacity, 0);
  head_.assign(capacity, -1);
  live_.assign(shape.joints * (cells_per_joint_ + 1), 0);
  live_count_.assign(shape.joints, 0);
  canonical_limit_.assign(shape.joints, kMinCanonicalLimit);
  cls_.assign(n_gc, 0);
  next_.assign(n_gc, -1);
  prev_.assign(n_gc, -1);
  std::size_t table = 16;
  while (table < 2 * cells_per_joint_) table *= 2;
  table_.assign(table, KeySlot{});
  table_mask_ = table - 1;
  small_table_.assign(std::min<std::size_t>(table, kSmallTableSlots), KeySlot{});
  keys_mask_ = small_table_.size() - 1;
  fired_classes_.assign(cells_per_joint_ + 1, 0);
  fired_.assign(n_gc, 0);
  reset();
}

void GranuleClasses::reset() noexcept {
  std::fill(trace_ns_.begin(), trace_ns_.end(), 0.0);
  free_size_ = free_.size();
  for (std::size_t k = 0; k < free_size_; ++k) free_[k] = static_cast<std::uint32_t>(free_size_ - 1 - k);
  const auto el = static_cast<float>(granule_.p.el_mv);
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    live_count_[j] = 0;
    canonical_limit_[j] = kMinCanonicalLimit;
    const auto base = static_cast<std::uint32_t>(j * mm_);
    const std::uint32_t c = new_class(j, el, 0, base, base);
    const std::size_t first = j * cells_per_joint_;
    for (std::size_t g = first + cells_per_joint_; g-- > first;) {
      cls_[g] = c;
      link(static_cast<std::uint32_t>(g), c);
    }
    for (std::size_t k = 0; k < mm_; ++k) prev_row_group_[base + k] = prev_col_group_[base + k] = 0;
    prev_row_first_[base] = prev_col_first_[base] = 0;
    row_groups_[j] = col_groups_[j] = 1;
    for (std::size_t k = 0; k < mm_; ++k) row_first_row_[base + k] = col_first_row_[base + k] = 0;  // one group
  }
  fired_count_ = 0;
}

std::size_t GranuleClasses::class_count() const noexcept {
  std::size_t n = 0;
  for (std::size_t c : live_count_) n += c;
  return n;
}

std::span<const std::uint32_t> GranuleClasses::advance() noexcept {
  fired_count_ = 0;
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    const std::size_t base = j * mm_;
    tabulate_pairs(j);
    const bool rows_split = group_side(j, &g_ab_[base], &f_ab_[base], &row_group_[base], &prev_row_group_[base],
                                       &row_first_[base], &prev_row_first_[base], &row_moves_[base], row_groups_[j],
                                       &row_first_row_[base]);
    const bool cols_split = group_side(j, &g_cd_[base], &f_cd_[base], &col_group_[base], &prev_col_group_[base],
                                       &col_first_[base], &prev_col_first_[base], &col_moves_[base], col_groups_[j],
                                       &col_first_row_[base]);
    if (rows_split || cols_split) rekey_movers(j);
    if (live_count_[j] > canonical_limit_[j]) {
      merge_equal_classes(j);
      canonical_limit_[j] = std::max(kMinCanonicalLimit, live_count_[j] + live_count_[j] / 16);
    }
    update_classes(j);
    std::copy_n(&row_group_[base], mm_, &prev_row_group_[base]);
    std::copy_n(&col_group_[base], mm_, &prev_col_group_[base]);
    std::copy_n(&row_first_[base], row_groups_[j], &prev_row_first_[base]);
    std::copy_n(&col_first_[base], col_groups_[j], &prev_col_first_[base]);
  }
  return {fired_.data(), fired_count_};
}

// The reference's expressions (CerebellarNetwork::integrate_granule), so the values match
// bit for bit. exp(x) rounds to 1 for -2^-54 < x <= 0 (it lies within half an ulp of 1, as
// glibc's 1 + x shortcut returns): a fibre silent for over ~37 AMPA time constants, most of
// them, costs no exp.
void GranuleClasses::tabulate_pairs(std::size_t j) noexcept {
  const LifParams& p = granule_.p;
  const double dt = granule_.dt_ms;
  const std::size_t M = m_;
  double* h = trace_ns_.data() + j * shape_.mf_per_joint();
  double mean[4 * 40], x[4 * 40], factor[4 * 40];  // mf_per_variable <= 40 (checked by the network)
  for (std::size_t m = 0; m < 4 * M; ++m) {  // no call inside: it vectorises
    mean[m] = h[m] * granule_.ampa.mean;
    x[m] = -dt * mean[m] / p.c_pf;
    h[m] *= granule_.ampa.decay;
  }
  for (std::size_t m = 0; m < 4 * M; ++m) factor[m] = x[m] > -0x1p-54 ? 1.0 : std::exp(x[m]);
  const std::size_t base = j * mm_;
  tabulate_joint(M, leak_, mean, factor, &g_ab_[base], &f_ab_[base], &g_cd_[base], &f_cd_[base]);
}

bool GranuleClasses::group_side(std::size_t, const float* g, const float* f, std::uint32_t* group,
                                std::uint32_t* prev_group, std::uint32_t* first_of_group, std::uint32_t* prev_first,
                                std::uint8_t* moves, std::size_t& n_groups, std::uint32_t* first_row) noexcept {
  const std::size_t n_prev = n_groups;
  // The common case (99 % of substeps in the bench): no old group split. The old groups are
  // then still valid (two that now share a value stay apart until the next full pass: exact,
  // only less merged). first_row[k] = first_of_group[prev_group[k]], kept since that pass.
  if (!any_row_left_its_group(mm_, g, f, first_row)) {
    std::copy_n(prev_group, mm_, group);
    std::fill_n(moves, mm_, std::uint8_t{0});
    return false;
  }
  std::uint64_t* const row_keys = scratch_row_keys_.data();
  for (std::size_t k = 0; k < mm_; ++k) row_keys[k] = pair_key(g[k], f[k]);
  std::uint64_t* keys = scratch_keys_.data();

  next_group_stamp();
  // Groups numbered in order of first appearance; a hash of the keys finds a seen one.
  std::size_t n = 0;
  std::uint32_t last = 0;
  for (std::size_t k = 0; k < mm_; ++k) {
    const std::uint64_t key = row_keys[k];
    std::uint32_t id = last;
    if (n == 0 || keys[last] != key) {
      std::size_t h = slot_hash(key, 0) & group_mask_;
      while (group_slots_[h].stamp == group_stamp_ && keys[group_slots_[h].group] != key) h = (h + 1) & group_mask_;
      if (group_slots_[h].stamp == group_stamp_) {
        id = group_slots_[h].group;
      } else {
        id = static_cast<std::uint32_t>(n);
        group_slots_[h] = {id, group_stamp_};
        keys[n] = key;
        first_of_group[n] = static_cast<std::uint32_t>(k);
        ++n;
      }
    }
    group[k] = last = id;
  }
  n_groups = n;
  for (std::size_t k = 0; k < mm_; ++k) first_row[k] = first_of_group[group[k]];
  // A row stays when it lands in the new group that took most of its old group's rows (so
  // a fibre starting to fire moves its own rows, not the silent rest); the others move.
  // prev_first[p] becomes a staying row of old group p, the representative rekey_movers uses.
  std::size_t* len = cand_len_.data();
  for (std::size_t p = 0; p < n_prev; ++p) len[p] = 0;
  for (std::size_t k = 0; k < mm_; ++k) {
    const std::uint32_t p = prev_group[k];
    Candidate* c = &cand_[p * kCandidates];
    std::size_t i = 0;
    while (i < len[p] && c[i].group != group[k]) ++i;
    if (i == len[p]) {
      if (len[p] == kCandidates) continue;  // a rare many-way split: counted among the first few
      c[i] = {group[k], static_cast<std::uint32_t>(k), 0};
      ++len[p];
    }
    ++c[i].rows;
  }
  for (std::size_t p = 0; p < n_prev; ++p) {
    if (len[p] == 0) continue;
    const Candidate* c = &cand_[p * kCandidates];
    std::size_t best = 0;
    for (std::size_t i = 1; i < len[p]; ++i)
      if (c[i].rows > c[best].rows) best = i;
    stay_[p] = c[best].group;
    prev_first[p] = c[best].first_row;
  }
  bool split = false;
  for (std::size_t k = 0; k < mm_; ++k) {
    moves[k] = group[k] != stay_[prev_group[k]];
    split |= moves[k] != 0;
  }
  return split;
}

void GranuleClasses::next_group_stamp() noexcept {
  if (++group_stamp_ == 0) {
    std::fill(group_slots_.begin(), group_slots_.end(), GroupSlot{});
    group_stamp_ = 1;
  }
}

void GranuleClasses::rekey_movers(std::size_t j) noexcept {
  const std::size_t base = j * mm_;
  const std::uint8_t* row_moves = &row_moves_[base];
  const std::uint8_t* col_moves = &col_moves_[base];
  // A class keeps its staying members: the first row (column) of its old group stays.
  const std::uint32_t* live = &live_[j * (cells_per_joint_ + 1)];
  for (std::size_t i = 0; i < live_count_[j]; ++i) {
    const std::uint32_t c = live[i];
    const std::size_t ab = rep_ab_[c] - base, cd = rep_cd_[c] - base;
    if (row_moves[ab]) rep_ab_[c] = static_cast<std::uint32_t>(base + prev_row_first_[base + prev_row_group_[base + ab]]);
    if (col_moves[cd]) rep_cd_[c] = static_cast<std::uint32_t>(base + prev_col_first_[base + prev_col_group_[base + cd]]);
  }
  next_table_stamp();
  const std::size_t first = j * cells_per_joint_;
  for (std::size_t ab = 0; ab < mm_; ++ab) {
    if (!row_moves[ab]) continue;
    for (std::size_t cd = 0; cd < mm_; ++cd)
      rekey(j, static_cast<std::uint32_t>(first + ab * mm_ + cd), static_cast<std::uint32_t>(ab),
            static_cast<std::uint32_t>(cd));
  }
  for (std::size_t cd = 0; cd < mm_; ++cd) {
    if (!col_moves[cd]) continue;
    for (std::size_t ab = 0; ab < mm_; ++ab)
      if (!row_moves[ab])
        rekey(j, static_cast<std::uint32_t>(first + ab * mm_ + cd), static_cast<std::uint32_t>(ab),
              static_cast<std::uint32_t>(cd));
  }
}

void GranuleClasses::next_table_stamp() noexcept {
  if (++stamp_ == 0) {
    for (KeySlot& s : table_) s.stamp = 0;
    for (KeySlot& s : small_table_) s.stamp = 0;
    stamp_ = 1;
  }
  keys_in_large_ = false;
  keys_mask_ = small_table_.size() - 1;
  keys_used_ = 0;
}

GranuleClasses::KeySlot& GranuleClasses::find_slot(std::uint64_t state, std::uint64_t groups) noexcept {
  KeySlot* const keys = keys_in_large_ ? table_.data() : small_table_.data();
  std::size_t h = slot_hash(state, groups) & keys_mask_;
  while (keys[h].stamp == stamp_ && !(keys[h].state == state && keys[h].groups == groups)) h = (h + 1) & keys_mask_;
  return keys[h];
}

void GranuleClasses::insert_slot(KeySlot& slot, std::uint64_t state, std::uint64_t groups, std::uint32_t cls) noexcept {
  slot = {state, groups, cls, stamp_};
  if (++keys_used_ * 2 <= keys_mask_ + 1 || keys_in_large_) return;
  // Half full: this pass's keys move to the large table (no entry there has this stamp).
  keys_in_large_ = true;
  keys_mask_ = table_mask_;
  for (const KeySlot& s : small_table_)
    if (s.stamp == stamp_) find_slot(s.state, s.groups) = s;
}

// Every member of a class has the class's row and column groups, so two classes of joint j
// with the same state and groups compute the same from now on: one takes the other's members
// (a write per member, no re-keying), so the class count falls back to the distinct states.
void GranuleClasses::merge_equal_classes(std::size_t j) noexcept {
  next_table_stamp();
  std::uint32_t* live = &live_[j * (cells_per_joint_ + 1)];
  for (std::size_t i = 0; i < live_count_[j];) {
    const std::uint32_t c = live[i];
    const std::uint64_t state = (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(v_mv_[c])) << 32) |
                                static_cast<std::uint32_t>(refractory_[c]);
    const std::uint64_t groups = (static_cast<std::uint64_t>(row_group_[rep_ab_[c]]) << 32) | col_group_[rep_cd_[c]];
    KeySlot& slot = find_slot(state, groups);
    if (slot.stamp != stamp_) {
      insert_slot(slot, state, groups, c);
      ++i;
      continue;
    }
    std::uint32_t into = slot.cls, gone = c;
    if (count_[c] > count_[into]) {
      // Keep the larger class and walk the smaller list (a cache miss per member): the two
      // swap places in live, so the one freed is still the one at position i.
      const std::uint32_t p = live_pos_[into];
      live[p] = c;
      live_pos_[c] = p;
      live[i] = into;
      live_pos_[into] = static_cast<std::uint32_t>(i);
      slot.cls = c;
      gone = into;
      into = c;
    }
    std::int32_t last = -1;
    for (std::int32_t cell = head_[gone]; cell >= 0; cell = next_[static_cast<std::size_t>(cell)]) {
      cls_[static_cast<std::size_t>(cell)] = into;
      last = cell;
    }
    if (last >= 0) {  // splice gone's list in front of into's
      next_[static_cast<std::size_t>(last)] = head_[into];
      if (head_[into] >= 0) prev_[static_cast<std::size_t>(head_[into])] = last;
      head_[into] = head_[gone];
      count_[into] += count_[gone];
    }
    head_[gone] = -1;
    count_[gone] = 0;
    free_class(j, gone);  // live[i] now holds another class: look at it next
  }
}

void GranuleClasses::rekey(std::size_t j, std::uint32_t cell, std::uint32_t ab, std::uint32_t cd) noexcept {
  const std::size_t base = j * mm_;
  const std::uint32_t c = cls_[cell];
  const std::uint64_t state = (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(v_mv_[c])) << 32) |
                              static_cast<std::uint32_t>(refractory_[c]);
  const std::uint64_t groups = (static_cast<std::uint64_t>(row_group_[base + ab]) << 32) | col_group_[base + cd];
  KeySlot& slot = find_slot(state, groups);
  std::uint32_t n;
  if (slot.stamp == stamp_) {
    n = slot.cls;
  } else {
    n = new_class(j, v_mv_[c], refractory_[c], static_cast<std::uint32_t>(base + ab),
                  static_cast<std::uint32_t>(base + cd));
    insert_slot(slot, state, groups, n);
  }
  unlink(cell, c);
  link(cell, n);
  cls_[cell] = n;
  if (count_[c] == 0) free_class(j, c);
  ++rekeyed_;
}

std::uint32_t GranuleClasses::new_class(std::size_t j, float v, std::int32_t r, std::uint32_t ab,
                                        std::uint32_t cd) noexcept {
  const std::uint32_t c = free_[--free_size_];
  v_mv_[c] = v;
  refractory_[c] = r;
  rep_ab_[c] = ab;
  rep_cd_[c] = cd;
  count_[c] = 0;
  head_[c] = -1;
  live_pos_[c] = static_cast<std::uint32_t>(live_count_[j]);
  live_[j * (cells_per_joint_ + 1) + live_count_[j]++] = c;
  return c;
}

void GranuleClasses::free_class(std::size_t j, std::uint32_t c) noexcept {
  std::uint32_t* live = &live_[j * (cells_per_joint_ + 1)];
  const std::uint32_t last = live[--live_count_[j]];
  live[live_pos_[c]] = last;
  live_pos_[last] = live_pos_[c];
  free_[free_size_++] = c;
}

void GranuleClasses::link(std::uint32_t cell, std::uint32_t c) noexcept {
  next_[cell] = head_[c];
  prev_[cell] = -1;
  if (head_[c] >= 0) prev_[static_cast<std::size_t>(head_[c])] = static_cast<std::int32_t>(cell);
  head_[c] = static_cast<std::int32_t>(cell);
  ++count_[c];
}

void GranuleClasses::unlink(std::uint32_t cell, std::uint32_t c) noexcept {
  const std::int32_t p = prev_[cell], n = next_[cell];
  if (p >= 0)
    next_[static_cast<std::size_t>(p)] = n;
  else
    head_[c] = n;
  if (n >= 0) prev_[static_cast<std::size_t>(n)] = p;
  --count_[c];
}

// The reference's cell update, once per class.
void GranuleClasses::update_classes(std::size_t j) noexcept {
  const LifParams& p = granule_.p;
  const auto gl = static_cast<float>(p.gl_ns), gl_el = static_cast<float>(p.gl_ns * p.el_mv);
  const auto e_exc = static_cast<float>(p.e_exc_mv), el = static_cast<float>(p.el_mv);
  const auto vthr = static_cast<float>(p.vthr_mv);
  const std::uint32_t* live = &live_[j * (cells_per_joint_ + 1)];
  const std::size_t n = live_count_[j];
  std::size_t n_fired = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = live[i];
    const std::uint32_t ab = rep_ab_[c], cd = rep_cd_[c];
    const float g_ab = g_ab_[ab], f_ab = f_ab_[ab];
    const float g = g_ab + g_cd_[cd];
    const float v_inf = (gl_el + g * e_exc) / (gl + g);
    const float v_new = v_inf + (v_mv_[c] - v_inf) * (f_ab * f_cd_[cd]);
    const std::int32_t held = refractory_[c] > 0;
    v_mv_[c] = held ? el : v_new;
    refractory_[c] -= held;
    if (v_mv_[c] >= vthr) fired_classes_[n_fired++] = c;
  }
  const std::size_t start = fired_count_;
  for (std::size_t k = 0; k < n_fired; ++k) {
    const std::uint32_t c = fired_classes_[k];
    v_mv_[c] = el;
    refractory_[c] = granule_.refractory_substeps;
    for (std::int32_t cell = head_[c]; cell >= 0; cell = next_[static_cast<std::size_t>(cell)])
      fired_[fired_count_++] = static_cast<std::uint32_t>(cell);
  }
  std::sort(fired_.begin() + static_cast<std::ptrdiff_t>(start), fired_.begin() + static_cast<std::ptrdiff_t>(fired_count_));
}

}  // namespace purkinje::cerebellar
