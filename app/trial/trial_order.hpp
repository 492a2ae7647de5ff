// Which trajectory segment each trial plays: fixed at configure time, so the RT path
// only indexes an array.
#pragma once

#include <cstdint>
#include <vector>

#include "config/task_config.hpp"

namespace purkinje::app {

// sequential: trial t plays segment t mod segments. random_segment: each trial draws a
// segment uniformly from a 64-bit Mersenne twister seeded with `seed` (rng() mod
// segments: a bias below 1e-18, and the same sequence on every standard library).
std::vector<std::uint32_t> trial_segments(TrialOrder order, std::size_t segments, std::uint64_t trials,
                                          std::uint64_t seed);

}  // namespace purkinje::app
