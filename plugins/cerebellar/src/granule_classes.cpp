#include "purkinje/cerebellar/granule_classes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace purkinje::cerebellar {
namespace {

// Live classes a joint may hold before its classes of equal state and input are merged.
constexpr std::size_t kMinLiveLimit = 64;
// Substeps after which a joint's classes are merged even though their count did not grow
// (classes of equal input converge to one state: after a burst of varied input, for one).
constexpr std::size_t kMergeEvery = 1024;
// Free slots a joint may hold beyond its live classes before it is compacted.
constexpr std::size_t kMinSlotLimit = 64;
// A re-keying or merging pass meets tens of keys, rarely thousands: it starts in a table that
// stays in L1 (24 kB) and moves to the worst-case one (768 kB at full size) when half full.
constexpr std::size_t kSmallTableSlots = 1024;

std::uint64_t pair_key(float g, float f) noexcept {
  return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(g)) << 32) | std::bit_cast<std::uint32_t>(f);
}

std::size_t slot_hash(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

}  // namespace

GranuleClasses::GranuleClasses(const NetworkShape& shape, const LifStepper& granule, double mf_gc_ns,
                               const VectorKernels& kernels)
    : shape_(shape), granule_(granule), kernels_(kernels), mf_gc_ns_(mf_gc_ns) {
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
  moved_cols_.assign(mm_, 0);

  // Before a re-keying pass a joint uses at most 2 live + kMinSlotLimit slots (past that it
  // is compacted), live <= cells; the pass adds at most one class per cell it moves.
  slot_capacity_ = 3 * cells_per_joint_ + kMinSlotLimit;
  const std::size_t capacity = shape.joints * slot_capacity_;
  v_mv_.assign(capacity, 0.0f);
  refractory_.assign(capacity, 0);
  for (auto* v : {&rep_ab_, &rep_cd_, &count_, &free_}) v->assign(capacity, 0);
  new_slot_.assign(slot_capacity_, 0);  // one joint's at a time, by local slot
  is_free_.assign(capacity, 0);
  moved_.assign(slot_capacity_, Moved{});
  slots_.assign(shape.joints, 0);
  live_.assign(shape.joints, 0);
  free_count_.assign(shape.joints, 0);
  since_merge_.assign(shape.joints, 0);
  live_limit_.assign(shape.joints, kMinLiveLimit);
  cls_.assign(n_gc, 0);
  std::size_t table = 16;
  while (table < 2 * cells_per_joint_) table *= 2;
  table_.assign(table, KeySlot{});
  table_mask_ = table - 1;
  small_table_.assign(std::min<std::size_t>(table, kSmallTableSlots), KeySlot{});
  keys_mask_ = small_table_.size() - 1;
  fired_slots_.assign(slot_capacity_, 0);
  slot_fired_.assign(slot_capacity_, 0);
  row_group_fired_.assign(mm_, 0);
  col_group_fired_.assign(mm_, 0);
  fired_.assign(n_gc, 0);
  reset();
}

void GranuleClasses::reset() noexcept {
  std::fill(trace_ns_.begin(), trace_ns_.end(), 0.0);
  const auto el = static_cast<float>(granule_.p.el_mv);
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    slots_[j] = free_count_[j] = 0;
    live_limit_[j] = kMinLiveLimit;
    since_merge_[j] = j * kMergeEvery / shape_.joints;  // the joints' merges in different ticks
    const std::uint32_t c = new_class(j, el, 0, 0, 0);
    count_[c] = static_cast<std::uint32_t>(cells_per_joint_);
    live_[j] = 1;
    std::fill_n(cls_.begin() + static_cast<std::ptrdiff_t>(j * cells_per_joint_), cells_per_joint_, c);
    const std::size_t base = j * mm_;
    for (std::size_t k = 0; k < mm_; ++k) prev_row_group_[base + k] = prev_col_group_[base + k] = 0;
    prev_row_first_[base] = prev_col_first_[base] = 0;
    row_groups_[j] = col_groups_[j] = 1;
    for (std::size_t k = 0; k < mm_; ++k) row_first_row_[base + k] = col_first_row_[base + k] = 0;  // one group
  }
  fired_count_ = 0;
}

std::size_t GranuleClasses::class_count() const noexcept {
  std::size_t n = 0;
  for (std::size_t c : live_) n += c;
  return n;
}

std::span<const std::uint32_t> GranuleClasses::advance() noexcept {
  fired_count_ = 0;
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    const std::size_t base = j * mm_;
    tabulate_pairs(j);
    // Now and then the groups are made afresh though none split (and the classes merged
    // below): groups that came to share a value become one.
    const bool regroup = since_merge_[j] + 1 >= kMergeEvery;
    const bool rows_split = group_side(regroup, &g_ab_[base], &f_ab_[base], &row_group_[base], &prev_row_group_[base],
                                       &row_first_[base], &prev_row_first_[base], &row_moves_[base], row_groups_[j],
                                       &row_first_row_[base]);
    const bool cols_split = group_side(regroup, &g_cd_[base], &f_cd_[base], &col_group_[base], &prev_col_group_[base],
                                       &col_first_[base], &prev_col_first_[base], &col_moves_[base], col_groups_[j],
                                       &col_first_row_[base]);
    if (rows_split || cols_split) rekey_movers(j);
    // Merged when the count grows, and now and then (classes also converge without growing).
    if (live_[j] > live_limit_[j] || ++since_merge_[j] >= kMergeEvery) {
      merge_equal_classes(j);
      live_limit_[j] = std::max(kMinLiveLimit, live_[j] + live_[j] / 16);
      since_merge_[j] = 0;
    }
    if (slots_[j] > 2 * live_[j] + kMinSlotLimit) compact(j);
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
  kernels_.tabulate_pairs(M, leak_, mean, factor, &g_ab_[base], &f_ab_[base], &g_cd_[base], &f_cd_[base]);
}

bool GranuleClasses::group_side(bool regroup, const float* g, const float* f, std::uint32_t* group,
                                std::uint32_t* prev_group, std::uint32_t* first_of_group, std::uint32_t* prev_first,
                                std::uint8_t* moves, std::size_t& n_groups, std::uint32_t* first_row) noexcept {
  const std::size_t n_prev = n_groups;
  // The common case (99 % of substeps in the bench): no old group split. The old groups are
  // then still valid (two that now share a value stay apart until the next full pass: exact,
  // only less merged). first_row[k] = first_of_group[prev_group[k]], kept since that pass.
  if (!regroup && !kernels_.any_row_left_its_group(mm_, g, f, first_row)) {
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
  const std::size_t first_slot = j * slot_capacity_;
  for (std::size_t c = first_slot; c < first_slot + slots_[j]; ++c) {
    const std::uint32_t ab = rep_ab_[c], cd = rep_cd_[c];
    if (row_moves[ab]) rep_ab_[c] = prev_row_first_[base + prev_row_group_[base + ab]];
    if (col_moves[cd]) rep_cd_[c] = prev_col_first_[base + prev_col_group_[base + cd]];
  }
  // The classes there are, by (state, groups): a moved cell joins one of the same key.
  next_table_stamp();
  for (auto c = static_cast<std::uint32_t>(first_slot); c < first_slot + slots_[j]; ++c) {
    if (count_[c] == 0) continue;
    const std::uint64_t state = state_key(c), groups = groups_key(j, rep_ab_[c], rep_cd_[c]);
    KeySlot& slot = find_slot(state, groups);
    if (slot.stamp != stamp_) insert_slot(slot, state, groups, c);
  }
  if (++pass_ == 0) {
    std::fill(moved_.begin(), moved_.end(), Moved{});
    pass_ = 1;
  }
  const std::uint32_t* rows = &row_group_[base];
  const std::uint32_t* cols = &col_group_[base];
  std::uint32_t* const cells = &cls_[j * cells_per_joint_];
  std::uint64_t moved_cells = 0;
  for (std::size_t ab = 0; ab < mm_; ++ab) {
    if (!row_moves[ab]) continue;
    std::uint32_t* const row = cells + ab * mm_;
    const std::uint32_t row_group = rows[ab] << 16;
    for (std::size_t cd = 0; cd < mm_; ++cd) row[cd] = moved_to(j, row[cd], row_group | cols[cd], ab, cd);
    moved_cells += mm_;
  }
  // Moved columns row by row: a row's cells share cache lines, a column's do not.
  std::size_t n_cols = 0;
  for (std::size_t cd = 0; cd < mm_; ++cd)
    if (col_moves[cd]) moved_cols_[n_cols++] = static_cast<std::uint32_t>(cd);
  for (std::size_t ab = 0; ab < mm_ && n_cols != 0; ++ab) {
    if (row_moves[ab]) continue;
    std::uint32_t* const row = cells + ab * mm_;
    const std::uint32_t row_group = rows[ab] << 16;
    for (std::size_t k = 0; k < n_cols; ++k) {
      const std::uint32_t cd = moved_cols_[k];
      row[cd] = moved_to(j, row[cd], row_group | cols[cd], ab, cd);
    }
    moved_cells += n_cols;
  }
  rekeyed_ += moved_cells;
  // The moves counted, and the emptied slots reused from the next pass on (this one's
  // look-ups still name them).
  live_[j] = 0;
  for (auto c = static_cast<std::uint32_t>(first_slot); c < first_slot + slots_[j]; ++c) {
    if (moved_[c - first_slot].stamp == pass_) settle(j, c);
    if (count_[c] != 0) ++live_[j];
  }
  for (auto c = static_cast<std::uint32_t>(first_slot); c < first_slot + slots_[j]; ++c)
    if (count_[c] == 0 && !is_free_[c]) release(j, c);
}

void GranuleClasses::release(std::size_t j, std::uint32_t c) noexcept {
  is_free_[c] = 1;
  free_[j * slot_capacity_ + free_count_[j]++] = c;
}

// The class a moved cell of class c, now in `groups` (row group << 16 | column group), goes
// to: the cells of one old class and one new pair of groups go to one class, so after the
// first of them the rest find it by the old class alone. Counted when the pass ends.
inline std::uint32_t GranuleClasses::moved_to(std::size_t j, std::uint32_t c, std::uint32_t groups, std::size_t ab,
                                              std::size_t cd) noexcept {
  Moved& m = moved_[c - j * slot_capacity_];
  if (m.stamp != pass_ || m.groups != groups) [[unlikely]]
    retarget(j, c, groups, ab, cd);
  ++m.cells;
  return m.cls;
}

// A class of the same state and groups: one there is, one made this pass, or a new one.
void GranuleClasses::retarget(std::size_t j, std::uint32_t c, std::uint32_t groups, std::size_t ab,
                              std::size_t cd) noexcept {
  Moved& m = moved_[c - j * slot_capacity_];
  if (m.stamp == pass_) settle(j, c);
  const std::uint64_t state = state_key(c), key = groups_key(j, static_cast<std::uint32_t>(ab), static_cast<std::uint32_t>(cd));
  KeySlot& slot = find_slot(state, key);
  std::uint32_t to = slot.cls;
  if (slot.stamp != stamp_) {
    to = new_class(j, v_mv_[c], refractory_[c], static_cast<std::uint32_t>(ab), static_cast<std::uint32_t>(cd));
    insert_slot(slot, state, key, to);
  }
  m = {groups, to, pass_, 0};
}

void GranuleClasses::settle(std::size_t j, std::uint32_t c) noexcept {
  Moved& m = moved_[c - j * slot_capacity_];
  count_[m.cls] += m.cells;
  count_[c] -= m.cells;
  m.cells = 0;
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

inline std::uint64_t GranuleClasses::state_key(std::uint32_t c) const noexcept {
  return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(v_mv_[c])) << 32) |
         static_cast<std::uint32_t>(refractory_[c]);
}

inline std::uint64_t GranuleClasses::groups_key(std::size_t j, std::uint32_t ab, std::uint32_t cd) const noexcept {
  return (static_cast<std::uint64_t>(row_group_[j * mm_ + ab]) << 32) | col_group_[j * mm_ + cd];
}

// Every member of a class has the class's row and column groups, so two classes of joint j
// with the same state and groups compute the same from now on: one takes the other's
// members (one pass over the joint's cells) and its slot is reused.
void GranuleClasses::merge_equal_classes(std::size_t j) noexcept {
  next_table_stamp();
  const auto first_slot = static_cast<std::uint32_t>(j * slot_capacity_);
  std::size_t merged = 0;
  std::uint32_t* const to = new_slot_.data();  // by local slot
  for (std::uint32_t c = first_slot; c < first_slot + slots_[j]; ++c) {
    to[c - first_slot] = c;
    if (count_[c] == 0) continue;
    const std::uint64_t state = state_key(c), groups = groups_key(j, rep_ab_[c], rep_cd_[c]);
    KeySlot& slot = find_slot(state, groups);
    if (slot.stamp != stamp_) {
      insert_slot(slot, state, groups, c);
      continue;
    }
    to[c - first_slot] = slot.cls;
    count_[slot.cls] += count_[c];
    count_[c] = 0;
    --live_[j];
    release(j, c);
    if (merged < kFewMerged) merged_[merged] = c;
    ++merged;
  }
  if (merged != 0) ++merges_;
  if (merged > kFewMerged) {  // the cells are renamed anyway: the free slots go too
    close_up(j);
    return;
  }
  // A few: one branch-free (vectorised) pass over the joint's cells each.
  std::uint32_t* const cells = &cls_[j * cells_per_joint_];
  for (std::size_t k = 0; k < merged; ++k) {
    const std::uint32_t gone = merged_[k], into = to[gone - first_slot];
    for (std::size_t i = 0; i < cells_per_joint_; ++i) cells[i] = cells[i] == gone ? into : cells[i];
  }
}

void GranuleClasses::compact(std::size_t j) noexcept {
  const auto first_slot = static_cast<std::uint32_t>(j * slot_capacity_);
  for (std::uint32_t c = first_slot; c < first_slot + slots_[j]; ++c) new_slot_[c - first_slot] = c;
  close_up(j);
}

// The live classes close up in their order and the free slots go; a class merged into an
// earlier one (new_slot_) follows it.
void GranuleClasses::close_up(std::size_t j) noexcept {
  const auto first_slot = static_cast<std::uint32_t>(j * slot_capacity_);
  std::uint32_t* const to = new_slot_.data();  // by local slot
  std::uint32_t kept = first_slot;
  for (std::uint32_t c = first_slot; c < first_slot + slots_[j]; ++c) {
    std::uint32_t& mine = to[c - first_slot];
    if (count_[c] == 0) {
      if (mine != c) mine = to[mine - first_slot];  // its class's, already placed
      continue;
    }
    mine = kept;  // kept <= c: its old content was read before
    is_free_[kept] = 0;
    v_mv_[kept] = v_mv_[c];
    refractory_[kept] = refractory_[c];
    rep_ab_[kept] = rep_ab_[c];
    rep_cd_[kept] = rep_cd_[c];
    count_[kept] = count_[c];
    ++kept;
  }
  relabel(j, slots_[j]);
  slots_[j] = kept - first_slot;
  free_count_[j] = 0;
  ++compactions_;
}

// Every cell of joint j to new_slot_ of its class (one of the joint's first `slots`).
void GranuleClasses::relabel(std::size_t j, std::size_t slots) noexcept {
  const auto first_slot = static_cast<std::uint32_t>(j * slot_capacity_);
  kernels_.relabel(cells_per_joint_, &cls_[j * cells_per_joint_], new_slot_.data(), first_slot, slots);
}

std::uint32_t GranuleClasses::new_class(std::size_t j, float v, std::int32_t r, std::uint32_t ab,
                                        std::uint32_t cd) noexcept {
  const auto c = free_count_[j] != 0 ? free_[j * slot_capacity_ + --free_count_[j]]
                                     : static_cast<std::uint32_t>(j * slot_capacity_ + slots_[j]++);
  v_mv_[c] = v;
  refractory_[c] = r;
  rep_ab_[c] = ab;
  rep_cd_[c] = cd;
  count_[c] = 0;  // live once a cell joins it
  is_free_[c] = 0;
  return c;
}

void GranuleClasses::update_classes(std::size_t j) noexcept {
  const LifParams& p = granule_.p;
  const std::size_t base = j * mm_, first_slot = j * slot_capacity_;
  GranuleStep step;
  step.g_ab = &g_ab_[base];
  step.f_ab = &f_ab_[base];
  step.g_cd = &g_cd_[base];
  step.f_cd = &f_cd_[base];
  step.pairs = mm_;
  step.set_cell(p);
  const std::size_t n_fired =
      kernels_.advance_granule_classes(step, slots_[j], &v_mv_[first_slot], &refractory_[first_slot],
                                       &rep_ab_[first_slot], &rep_cd_[first_slot], fired_slots_.data());
  if (n_fired != 0) emit_fired(j, n_fired);
}

// The cells of the classes that fired, ascending: they lie in the rows of their row groups
// and the columns of their column groups.
void GranuleClasses::emit_fired(std::size_t j, std::size_t n_fired) noexcept {
  const std::size_t base = j * mm_, first_slot = j * slot_capacity_;
  const auto el = static_cast<float>(granule_.p.el_mv);
  for (std::size_t k = 0; k < n_fired; ++k) {
    const std::uint32_t local = fired_slots_[k], c = static_cast<std::uint32_t>(first_slot + local);
    v_mv_[c] = el;
    refractory_[c] = granule_.refractory_substeps;
    if (count_[c] == 0) continue;  // an emptied slot: no cell names it
    slot_fired_[local] = 1;
    row_group_fired_[row_group_[base + rep_ab_[c]]] = 1;
    col_group_fired_[col_group_[base + rep_cd_[c]]] = 1;
  }
  const std::uint32_t* rows = &row_group_[base];
  const std::uint32_t* cols = &col_group_[base];
  const std::uint32_t* cells = &cls_[j * cells_per_joint_];
  const auto first_gc = static_cast<std::uint32_t>(j * cells_per_joint_);
  for (std::size_t ab = 0; ab < mm_; ++ab) {
    if (!row_group_fired_[rows[ab]]) continue;
    for (std::size_t cd = 0; cd < mm_; ++cd) {
      const std::size_t k = ab * mm_ + cd;
      if (col_group_fired_[cols[cd]] && slot_fired_[cells[k] - first_slot])
        fired_[fired_count_++] = first_gc + static_cast<std::uint32_t>(k);
    }
  }
  for (std::size_t k = 0; k < n_fired; ++k) {
    const std::uint32_t local = fired_slots_[k], c = static_cast<std::uint32_t>(first_slot + local);
    slot_fired_[local] = 0;
    row_group_fired_[row_group_[base + rep_ab_[c]]] = 0;
    col_group_fired_[col_group_[base + rep_cd_[c]]] = 0;
  }
}

}  // namespace purkinje::cerebellar
