// The LTD kernel of the PF-PC plasticity (paper eq. 17).
#pragma once

#include <cmath>

namespace purkinje::cerebellar {

// k(x), x = t_pf - t_cf; peaks at 1 for x = -tau and is 0 from x = -dk on.
inline double ltd_kernel(double x_s, double tau_s, double dk_s) noexcept {
  if (!(x_s < -dk_s)) return 0.0;
  const double u = (x_s + dk_s) / (tau_s - dk_s);
  return -u * std::exp(u + 1.0);
}

}  // namespace purkinje::cerebellar
