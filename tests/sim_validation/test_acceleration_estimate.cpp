// The acceleration estimate against the analytic responses of its two stages.
#include "purkinje/sim/acceleration_estimate.hpp"
#include "purkinje/types/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace purkinje::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPeriod_s = 0.01;  // the dataset's 100 Hz

std::vector<double> sampled_sine(double frequency_hz, std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = std::sin(2.0 * kPi * frequency_hz * kPeriod_s * k);
  return x;
}

// Forward-backward second-order Butterworth, bilinear with pre-warping.
double filtfilt_gain(double frequency_hz, double cutoff_hz) {
  const double r = std::tan(kPi * frequency_hz * kPeriod_s) / std::tan(kPi * cutoff_hz * kPeriod_s);
  return 1.0 / (1.0 + r * r * r * r);
}

TEST(ButterworthLowpass, UnitGainAtDc) {
  const Biquad s = butterworth_lowpass(8.0, kPeriod_s);
  EXPECT_NEAR((s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2), 1.0, 1e-12);
}

TEST(ButterworthLowpass, RejectsCutoffAtOrAboveNyquist) {
  EXPECT_THROW(butterworth_lowpass(50.0, kPeriod_s), purkinje::RecordingError);
  EXPECT_THROW(butterworth_lowpass(0.0, kPeriod_s), purkinje::RecordingError);
}

TEST(Filtfilt, KeepsAConstantUnchangedEndsIncluded) {
  // Started at steady state: a constant never sees a transient.
  const std::vector<double> constant(50, 0.7);
  const std::vector<double> y = filtfilt(butterworth_lowpass(8.0, kPeriod_s), constant);
  for (const double v : y) EXPECT_NEAR(v, 0.7, 1e-12);  // round-off
}

TEST(Filtfilt, KeepsARampWithEndsWithinTheSettlingTolerance) {
  // A zero-phase filter with unit DC gain passes a line exactly once settled. At the ends
  // the odd reflection continues the line, and the padding lasts until the impulse
  // response has fallen to 1e-3: the start-up transient is under 1e-3 of a step there.
  constexpr double kStep = 0.02;
  std::vector<double> ramp(300);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 0.5 + kStep * k;
  const std::vector<double> y = filtfilt(butterworth_lowpass(8.0, kPeriod_s), ramp);
  for (std::size_t k = 0; k < ramp.size(); ++k) {
    const bool interior = k >= 100 && k < ramp.size() - 100;
    EXPECT_NEAR(y[k], ramp[k], interior ? 1e-9 : 1e-3 * kStep) << k;
  }
}

TEST(Filtfilt, SineAtTheCutoffComesOutAtHalfAmplitudeInPhase) {
  constexpr double kCutoff_hz = 8.0;
  const std::size_t n = 1000;
  const std::vector<double> y = filtfilt(butterworth_lowpass(kCutoff_hz, kPeriod_s),
                                         sampled_sine(kCutoff_hz, n));
  const std::vector<double> x = sampled_sine(kCutoff_hz, n);
  // Away from the ends the response is the steady state: exactly gain * input.
  for (std::size_t k = 100; k < n - 100; ++k) EXPECT_NEAR(y[k], 0.5 * x[k], 1e-9) << k;
}

TEST(Filtfilt, MatchesTheAnalyticGainAcrossTheBand) {
  for (const double f_hz : {0.5, 2.0, 5.0, 12.0, 20.0}) {
    const std::size_t n = 1200;
    const std::vector<double> x = sampled_sine(f_hz, n);
    const std::vector<double> y = filtfilt(butterworth_lowpass(8.0, kPeriod_s), x);
    const double g = filtfilt_gain(f_hz, 8.0);
    for (std::size_t k = 100; k < n - 100; ++k) ASSERT_NEAR(y[k], g * x[k], 1e-9) << f_hz << " Hz";
  }
}

TEST(CentralDifference, HasGainSinOverArgumentAndNoPhaseError) {
  constexpr double kF_hz = 3.0;
  const double w = 2.0 * kPi * kF_hz;
  const double gain = std::sin(w * kPeriod_s) / (w * kPeriod_s);
  const std::vector<double> dx = central_difference(sampled_sine(kF_hz, 200), kPeriod_s);
  for (std::size_t k = 1; k + 1 < dx.size(); ++k)
    ASSERT_NEAR(dx[k], gain * w * std::cos(w * kPeriod_s * k), 1e-9) << k;
}

}  // namespace
}  // namespace purkinje::sim
