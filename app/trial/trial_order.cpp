#include "trial/trial_order.hpp"

#include <random>

namespace purkinje::app {

std::vector<std::uint32_t> trial_segments(TrialOrder order, std::size_t segments, std::uint64_t trials,
                                          std::uint64_t seed) {
  std::vector<std::uint32_t> out(trials, 0);
  if (segments == 0) return out;
  std::mt19937_64 rng(seed);
  for (std::uint64_t t = 0; t < trials; ++t)
    out[t] = static_cast<std::uint32_t>(order == TrialOrder::kSequential ? t % segments : rng() % segments);
  return out;
}

}  // namespace purkinje::app
