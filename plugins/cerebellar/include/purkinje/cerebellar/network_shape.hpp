// Sizes of the cerebellar network. The paper's network is the default; tests shrink it.
#pragma once

#include <cstddef>

namespace purkinje::cerebellar {

struct NetworkShape {
  // Encoded variables per joint: desired q, actual q, desired qdot, actual qdot.
  static constexpr std::size_t kVariables = 4;

  std::size_t joints = 6;            // micro-complexes, one per learned joint
  std::size_t mf_per_variable = 10;  // receptive fields per encoded variable
  std::size_t cells_per_side = 50;   // CF = PC = DCN per joint and side (agonist, antagonist)

  std::size_t mf_per_joint() const noexcept { return kVariables * mf_per_variable; }
  std::size_t mf_count() const noexcept { return joints * mf_per_joint(); }
  // One granule cell per combination of one fibre from each of the four subgroups.
  std::size_t gc_per_joint() const noexcept {
    const std::size_t m = mf_per_variable;
    return m * m * m * m;
  }
  std::size_t gc_count() const noexcept { return joints * gc_per_joint(); }
  std::size_t pc_per_joint() const noexcept { return 2 * cells_per_side; }
  // CF, PC and DCN layers share this count: they are wired one-to-one.
  std::size_t pc_count() const noexcept { return joints * pc_per_joint(); }

  bool operator==(const NetworkShape&) const = default;
};

}  // namespace purkinje::cerebellar
