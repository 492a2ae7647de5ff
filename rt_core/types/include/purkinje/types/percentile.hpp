// The one percentile convention of the product: nearest rank, the smallest value with at least
// a fraction p of the sample at or below it (index ceil(p n) - 1, so p = 1 is the maximum).
// The loop's TickStats follows the same rule on its histogram. Off-RT: these allocate nothing
// but reorder or read a sample sized by the caller.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <vector>

namespace purkinje {

// The index of the p percentile (p in [0, 1]) in a sorted sample of n > 0 values.
inline std::size_t percentile_index(std::size_t n, double p) noexcept {
  const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(n));
  return rank < 1.0 ? 0 : std::min(n, static_cast<std::size_t>(rank)) - 1;
}

// Of a sorted sample; 0 when it is empty.
inline double percentile_of_sorted(const std::vector<double>& sorted, double p) noexcept {
  return sorted.empty() ? 0.0 : sorted[percentile_index(sorted.size(), p)];
}

// Of any sample; 0 when it is empty. Reorders `values`.
inline double percentile(std::vector<double>& values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t index = percentile_index(values.size(), p);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index), values.end());
  return values[index];
}

}  // namespace purkinje
