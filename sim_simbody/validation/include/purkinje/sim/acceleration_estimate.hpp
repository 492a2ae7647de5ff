// Joint accelerations from a recorded velocity: a zero-phase low-pass (second-order
// Butterworth run forward and backward), then central differences. Zero phase matters:
// a lagging acceleration would be read as a model error in the inertial torque.
#pragma once

#include <vector>

namespace purkinje::sim {

// y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2]
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

// Bilinear transform with the cutoff pre-warped, so run forward and backward the amplitude
// gain is exactly 1 / (1 + (tan(pi f T) / tan(pi fc T))^4): 1/2 at the cutoff, 1 at DC.
// Throws RecordingError unless 0 < cutoff_hz < 1 / (2 sample_period_s).
Biquad butterworth_lowpass(double cutoff_hz, double sample_period_s);

// Forward then backward over x, padded at both ends by odd reflection (as long as the
// impulse response takes to fall to 1e-3) and started at steady state, so the ends
// keep their value and slope instead of ringing.
std::vector<double> filtfilt(const Biquad& section, const std::vector<double>& x);

// (x[k+1] - x[k-1]) / 2T inside, one-sided at the two ends (callers trim those).
// On sin(w t) the inner gain is sin(w T) / (w T), with no phase error.
std::vector<double> central_difference(const std::vector<double>& x, double sample_period_s);

struct AccelerationFilter {
  // Baxter's recorded motions lie below ~2 Hz (the dataset's slowest periods are 2 s with
  // harmonics); at 8 Hz their gain is above 0.996, while velocity noise above 8 Hz,
  // amplified by differentiation (2 pi f), is cut. Measured choices: docs/dynamics-validation.md.
  double cutoff_hz = 8.0;
  // Samples dropped at each end, where padding shapes the filtered signal.
  double edge_trim_s = 0.5;
};

}  // namespace purkinje::sim
