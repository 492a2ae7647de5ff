#include "purkinje/sim/acceleration_estimate.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace purkinje::sim {
namespace {

// Direct form II transposed, state set so a constant input x0 gives y = x0 from the start.
void filter_in_place(const Biquad& s, std::vector<double>& x) {
  const double x0 = x.front();
  double z2 = (s.b2 - s.a2) * x0;
  double z1 = (s.b1 - s.a1) * x0 + z2;
  for (double& v : x) {
    const double in = v;
    const double out = s.b0 * in + z1;
    z1 = s.b1 * in - s.a1 * out + z2;
    z2 = s.b2 * in - s.a2 * out;
    v = out;
  }
}

std::size_t settling_samples(const Biquad& s) {
  // Complex pole pair of radius sqrt(a2): the impulse response decays as r^k.
  const double r = std::sqrt(std::max(s.a2, 0.0));
  if (r <= 1e-12) return 2;
  return static_cast<std::size_t>(std::ceil(std::log(1e-3) / std::log(r))) + 2;
}

}  // namespace

Biquad butterworth_lowpass(double cutoff_hz, double sample_period_s) {
  if (!(sample_period_s > 0.0) || !(cutoff_hz > 0.0) || !(cutoff_hz * sample_period_s < 0.5))
    throw RecordingError("butterworth_lowpass: cutoff " + std::to_string(cutoff_hz) +
                                " Hz must lie between 0 and the Nyquist rate 1/(2*" +
                                std::to_string(sample_period_s) + " s)");
  const double k = std::tan(std::numbers::pi * cutoff_hz * sample_period_s);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  Biquad s;
  s.b0 = k * k * norm;
  s.b1 = 2.0 * s.b0;
  s.b2 = s.b0;
  s.a1 = 2.0 * (k * k - 1.0) * norm;
  s.a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  return s;
}

std::vector<double> filtfilt(const Biquad& section, const std::vector<double>& x) {
  if (x.size() < 2) return x;
  const std::size_t n = x.size();
  const std::size_t pad = std::min(n - 1, settling_samples(section));
  std::vector<double> padded;
  padded.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) padded.push_back(2.0 * x.front() - x[i]);
  padded.insert(padded.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) padded.push_back(2.0 * x.back() - x[n - 1 - i]);

  filter_in_place(section, padded);
  std::reverse(padded.begin(), padded.end());
  filter_in_place(section, padded);
  std::reverse(padded.begin(), padded.end());
  return {padded.begin() + static_cast<std::ptrdiff_t>(pad),
          padded.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

std::vector<double> central_difference(const std::vector<double>& x, double sample_period_s) {
  const std::size_t n = x.size();
  std::vector<double> dx(n, 0.0);
  if (n < 2) return dx;
  for (std::size_t k = 1; k + 1 < n; ++k) dx[k] = (x[k + 1] - x[k - 1]) / (2.0 * sample_period_s);
  dx.front() = (x[1] - x[0]) / sample_period_s;
  dx.back() = (x[n - 1] - x[n - 2]) / sample_period_s;
  return dx;
}

}  // namespace purkinje::sim
