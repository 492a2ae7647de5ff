// The granule layer computed once per class of identical cells, bit for bit the reference's.
//
// GC (a, b, c, d) of a joint integrates g = g_ab + g_cd and f = f_ab f_cd of its fibre pairs
// (a, b) and (c, d) (cerebellar_network.cpp tabulates these per substep). Two cells with the
// same pair values (bitwise) and the same state (V, refractory) compute the same result, so
// the cells are kept in classes of equal state and equal input; each substep costs one
// update per class, and the pair values come from the reference's own expressions.
//
// A class stays valid while the partition of rows (pairs ab) by value and of columns (pairs
// cd) by value does not split. A split happens when a fibre starts firing (or, rarely, when a
// rounding coincidence ends): only the cells of rows and columns that left their group are
// re-keyed, by (state, new groups), so cells that converged to the same state merge. When a
// joint's class count grows by 1/16, its classes of equal state and groups merge. With one
// active fibre per subgroup a joint's 10^4 cells fall into tens of classes. The partition is
// checked first against the last one (usually unchanged).
//
// Lists-free: a cell holds its class's slot, nothing more. A class's state sits in its slot,
// slots in update order (one vector pass over a joint's slots, vector_kernels.hpp). Every
// member of a class lies in the rows of its row group and the columns of its column group,
// so a firing class's cells are found by scanning those rows, already in ascending order;
// a re-keyed cell's new class is looked up by its old one (the same for most of a row).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "purkinje/cerebellar/lif_neuron.hpp"
#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/cerebellar/vector_kernels.hpp"

namespace purkinje::cerebellar {

class GranuleClasses {
 public:
  GranuleClasses() = default;
  // Off-RT: sizes every buffer for the worst case (every cell its own class).
  GranuleClasses(const NetworkShape& shape, const LifStepper& granule, double mf_gc_ns,
                 const VectorKernels& kernels = best_kernels());

  // RT: all cells at rest in one class per joint, fibre traces zero.
  void reset() noexcept;
  // RT: a mossy-fibre spike arriving at this substep (before advance()).
  void receive(std::uint32_t mf) noexcept { trace_ns_[mf] += mf_gc_ns_; }
  // RT: one substep of every cell; returns the cells firing at its end, ascending.
  std::span<const std::uint32_t> advance() noexcept;

  float potential_mv(std::uint32_t gc) const noexcept { return v_mv_[cls_[gc]]; }
  int refractory_left(std::uint32_t gc) const noexcept { return refractory_[cls_[gc]]; }
  // Live classes now; since construction, cells re-keyed (work done on input changes),
  // merging passes that merged classes and compactions of a joint's slots (the free ones
  // gone, which a merging pass renaming every cell also does).
  std::size_t class_count() const noexcept;
  std::uint64_t rekeyed_cells() const noexcept { return rekeyed_; }
  std::uint64_t merges() const noexcept { return merges_; }
  std::uint64_t compactions() const noexcept { return compactions_; }

 private:
  struct KeySlot {
    std::uint64_t state = 0, groups = 0;
    std::uint32_t cls = 0, stamp = 0;
  };
  void tabulate_pairs(std::size_t j) noexcept;
  // Groups the MM pair values of one side of a joint (afresh when `regroup`, else only when
  // a group split); true when one split.
  bool group_side(bool regroup, const float* g, const float* f, std::uint32_t* group, std::uint32_t* prev_group,
                  std::uint32_t* first_of_group, std::uint32_t* prev_first, std::uint8_t* moves,
                  std::size_t& n_groups, std::uint32_t* first_row) noexcept;
  void next_group_stamp() noexcept;
  void rekey_movers(std::size_t j) noexcept;
  std::uint32_t moved_to(std::size_t j, std::uint32_t c, std::uint32_t groups, std::size_t ab, std::size_t cd) noexcept;
  void retarget(std::size_t j, std::uint32_t c, std::uint32_t groups, std::size_t ab, std::size_t cd) noexcept;
  void settle(std::size_t j, std::uint32_t c) noexcept;
  void next_table_stamp() noexcept;
  KeySlot& find_slot(std::uint64_t state, std::uint64_t groups) noexcept;
  void insert_slot(KeySlot& slot, std::uint64_t state, std::uint64_t groups, std::uint32_t cls) noexcept;
  std::uint64_t state_key(std::uint32_t c) const noexcept;
  std::uint64_t groups_key(std::size_t j, std::uint32_t ab, std::uint32_t cd) const noexcept;
  void release(std::size_t j, std::uint32_t c) noexcept;
  void merge_equal_classes(std::size_t j) noexcept;
  void compact(std::size_t j) noexcept;
  void close_up(std::size_t j) noexcept;
  void relabel(std::size_t j, std::size_t slots) noexcept;
  std::uint32_t new_class(std::size_t j, float v, std::int32_t r, std::uint32_t ab, std::uint32_t cd) noexcept;
  void update_classes(std::size_t j) noexcept;
  void emit_fired(std::size_t j, std::size_t n_fired) noexcept;

  NetworkShape shape_;
  LifStepper granule_;
  VectorKernels kernels_;
  double mf_gc_ns_ = 0.18;
  double leak_ = 1.0;
  std::size_t m_ = 0, mm_ = 0, cells_per_joint_ = 0;

  std::vector<double> trace_ns_;  // one AMPA trace per MF (all MF->GC weights are equal)
  std::vector<float> g_ab_, f_ab_, g_cd_, f_cd_;  // pair values, joints * MM each
  // Groups of equal pair values, per joint (local indices), now and one substep ago.
  std::vector<std::uint32_t> row_group_, prev_row_group_, col_group_, prev_col_group_;
  std::vector<std::uint32_t> row_first_, prev_row_first_, col_first_, prev_col_first_;
  std::vector<std::size_t> row_groups_, col_groups_;
  std::vector<std::uint8_t> row_moves_, col_moves_;
  // The first row (column) of each row's group, local index, as of the last full pass.
  std::vector<std::uint32_t> row_first_row_, col_first_row_;
  std::vector<std::uint64_t> scratch_keys_, scratch_row_keys_;  // by group, by row
  struct GroupSlot {
    std::uint32_t group = 0, stamp = 0;
  };
  std::vector<GroupSlot> group_slots_;  // pair key -> group, open addressing cleared by stamp
  std::uint32_t group_stamp_ = 0;
  std::size_t group_mask_ = 0;
  struct Candidate {
    std::uint32_t group = 0, first_row = 0, rows = 0;
  };
  static constexpr std::size_t kCandidates = 8;  // new groups tracked per old group
  std::vector<Candidate> cand_;
  std::vector<std::size_t> cand_len_;
  std::vector<std::uint32_t> stay_, moved_cols_;

  // Class slots: joint j owns [j * slot_capacity_, (j + 1) * slot_capacity_), used up to
  // slots_[j]; a slot whose count fell to 0 is free (it may be computed, but no cell names
  // it) and is reused by a later class. State, a representative row and column (local pair
  // indices) and the member count per slot; per cell its class's slot.
  std::size_t slot_capacity_ = 0;
  std::vector<std::size_t> slots_, live_, live_limit_, free_count_, since_merge_;
  std::vector<std::uint32_t> free_;  // per joint, slot_capacity_ entries
  std::vector<std::uint8_t> is_free_;  // per slot
  std::vector<float> v_mv_;
  std::vector<std::int32_t> refractory_;
  std::vector<std::uint32_t> rep_ab_, rep_cd_, count_;
  std::vector<std::uint32_t> cls_;
  // Re-keying: per old class, the class its cells of one pair of new groups (row group << 16
  // | column group; fewer than 2^16 pairs a side) go to, and how many went, not yet counted.
  struct Moved {
    std::uint32_t groups = 0, cls = 0, stamp = 0, cells = 0;
  };
  std::vector<Moved> moved_;  // the joint being re-keyed's, by local slot
  std::uint32_t pass_ = 0;
  std::vector<std::uint32_t> new_slot_;  // merging and compaction, one joint's: old slot (local) -> new slot
  // Merged classes whose members are renamed one class at a time (more: through new_slot_).
  static constexpr std::size_t kFewMerged = 4;
  std::uint32_t merged_[kFewMerged] = {};

  std::vector<KeySlot> table_;  // open addressing, cleared by stamp
  std::uint32_t stamp_ = 0;
  std::size_t table_mask_ = 0;
  std::vector<KeySlot> small_table_;  // where each pass starts (see kSmallTableSlots)
  bool keys_in_large_ = false;         // this pass moved to table_
  std::size_t keys_mask_ = 0, keys_used_ = 0;

  // Firing: the slots at threshold (local), and flags by slot, row group and column group.
  std::vector<std::uint32_t> fired_slots_;
  std::vector<std::uint8_t> slot_fired_, row_group_fired_, col_group_fired_;
  std::vector<std::uint32_t> fired_;
  std::size_t fired_count_ = 0;
  std::uint64_t rekeyed_ = 0, merges_ = 0, compactions_ = 0;
};

}  // namespace purkinje::cerebellar
