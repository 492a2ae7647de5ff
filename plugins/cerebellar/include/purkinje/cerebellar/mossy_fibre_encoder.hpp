// Mossy fibres: per joint and variable, M receptive fields with centres evenly spaced over
// [min, max] and half-spacing width, so exactly the nearest field fires; values outside
// the range are clamped to the end fields. The active fibre fires every step.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::cerebellar {

struct FieldRange {
  double min = 0.0;
  double max = 0.0;
};

// Subgroup order within a joint's fibres.
enum class MossyVariable : std::size_t { kDesiredPosition = 0, kActualPosition, kDesiredVelocity, kActualVelocity };

using JointFieldRanges = std::array<FieldRange, NetworkShape::kVariables>;

class MossyFibreEncoder {
 public:
  MossyFibreEncoder() = default;
  // Off-RT; throws ParameterError unless min < max for every range.
  MossyFibreEncoder(const NetworkShape& shape, std::vector<JointFieldRanges> ranges)
      : shape_(shape), ranges_(std::move(ranges)) {
    if (ranges_.size() != shape.joints)
      throw ParameterError("mossy fibres: expected one set of ranges per joint");
    for (std::size_t j = 0; j < ranges_.size(); ++j)
      for (const FieldRange& r : ranges_[j])
        if (!(r.min < r.max))
          throw ParameterError("mossy fibres: joint " + std::to_string(j) + ": expected min < max, got [" +
                                      std::to_string(r.min) + ", " + std::to_string(r.max) + "]");
  }

  // The field of `x` in [0, M): nearest centre, clamped.
  std::size_t field(double x, const FieldRange& r) const noexcept {
    const std::size_t m = shape_.mf_per_variable;
    if (m < 2 || !(x == x)) return 0;
    const double u = (x - r.min) / (r.max - r.min) * static_cast<double>(m - 1);
    return static_cast<std::size_t>(std::clamp(std::lround(u), 0L, static_cast<long>(m - 1)));
  }

  // Writes the 4 active fibres of every joint into `out` (size 4 * joints).
  void encode(const JointVector& q_desired, const JointVector& q_actual, const JointVector& qdot_desired,
              const JointVector& qdot_actual, std::span<std::uint32_t> out) const noexcept {
    const std::size_t m = shape_.mf_per_variable;
    for (std::size_t j = 0; j < shape_.joints; ++j) {
      const double x[NetworkShape::kVariables] = {q_desired[j], q_actual[j], qdot_desired[j], qdot_actual[j]};
      for (std::size_t v = 0; v < NetworkShape::kVariables; ++v)
        out[j * NetworkShape::kVariables + v] =
            static_cast<std::uint32_t>(j * shape_.mf_per_joint() + v * m + field(x[v], ranges_[j][v]));
    }
  }

  const std::vector<JointFieldRanges>& ranges() const noexcept { return ranges_; }

 private:
  NetworkShape shape_;
  std::vector<JointFieldRanges> ranges_;
};

}  // namespace purkinje::cerebellar
