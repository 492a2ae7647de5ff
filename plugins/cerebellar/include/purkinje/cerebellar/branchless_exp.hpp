// exp(x) without branches or calls, so the PC and DCN loops that call it vectorise (glibc's
// exp is one call per element). x = n ln2 + r with |r| <= ln2/2 (Cody-Waite), then Taylor to
// r^13 (remainder < 5e-18) by Estrin's scheme: within 2 ulp of std::exp (tests/cerebellar/test_fast_network.cpp).
#pragma once

#include <bit>
#include <cstdint>

namespace purkinje::cerebellar {

inline double branchless_exp(double x) noexcept {
  x = x < -700.0 ? -700.0 : (x > 700.0 ? 700.0 : x);
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  const double t = x * 1.4426950408889634 + kShift;
  const double n = t - kShift;
  const double r = (x - n * 6.93147180369123816490e-01) - n * 1.90821492927058770002e-10;
  // Estrin's scheme: a few independent products instead of Horner's chain of 13.
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q0 = (1.0 + r) + r2 * (0.5 + r * (1.0 / 6.0));
  const double q1 = (1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0 + r * (1.0 / 5040.0));
  const double q2 = (1.0 / 40320.0 + r * (1.0 / 362880.0)) + r2 * (1.0 / 3628800.0 + r * (1.0 / 39916800.0));
  const double q3 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double p = (q0 + r4 * q1) + r8 * (q2 + r4 * q3);
  const auto k = static_cast<std::uint64_t>(std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift));
  return p * std::bit_cast<double>((k + 1023u) << 52);
}

}  // namespace purkinje::cerebellar
