#include "trial/trial_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace purkinje::app {
namespace {

constexpr std::size_t kJoints = 6;      // s0..w1, the paper's N
constexpr std::size_t kSamples = 1000;  // the paper's K: one 2 s trial at 500 Hz
constexpr double kPeriodS = 0.002;
constexpr std::size_t kDelay = 25;      // 50 ms efferent delay / 2 ms

JointVector filled(double x) {
  JointVector v{};
  v.fill(x);
  return v;
}

TEST(TrialMetrics, ConstantOffsetGivesThatOffset) {
  TrialMetrics m(kJoints, kDelay, kSamples);
  m.begin_trial();
  for (std::size_t k = 0; k < kSamples; ++k) {
    const JointVector desired = filled(0.3 * std::sin(static_cast<double>(k) * 0.01));
    JointVector actual = desired;
    for (double& a : actual) a -= 0.1;
    m.add(desired, actual, filled(2.0), 1.0);
  }
  const TrialResult r = m.result();
  EXPECT_EQ(r.samples, kSamples);
  EXPECT_NEAR(r.mae_rad, 0.1, 1e-12);
  for (std::size_t j = 0; j < kJoints; ++j) EXPECT_NEAR(r.mae_joint_rad[j], 0.1, 1e-12);
  EXPECT_NEAR(r.max_abs_err_rad, 0.1, 1e-12);
  EXPECT_NEAR(r.torque_rms_nm, 2.0, 1e-12);  // RMS of a constant is the constant
}

TEST(TrialMetrics, SineOffsetGivesTwoAOverPi) {
  // Mean of |A sin| over whole periods is 2A/pi; sampled N = 500 times a period (the trial
  // holds 2 periods) it is exactly A * 2 cot(pi/N) / N, which is 2A/pi within (pi/N)^2/3.
  const double a = 0.05, n = 500.0;
  TrialMetrics m(kJoints, kDelay, kSamples);
  m.begin_trial();
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * kPeriodS;
    m.add(filled(0.0), filled(a * std::sin(2.0 * std::numbers::pi * t)), filled(0.0), 1.0);
  }
  const TrialResult r = m.result();
  EXPECT_NEAR(r.mae_rad, a * 2.0 / std::tan(std::numbers::pi / n) / n, 1e-12);
  EXPECT_NEAR(r.mae_rad, 2.0 * a / std::numbers::pi, 2.0 * a / std::numbers::pi * 1.4e-5);
  EXPECT_NEAR(r.max_abs_err_rad, a, 1e-12);
}

TEST(TrialMetrics, OnlyTheFirstSixJointsCount) {
  TrialMetrics m(kJoints, kDelay, kSamples);
  m.begin_trial();
  JointVector actual{};
  actual[0] = 0.6;  // s0 off by 0.6, w2 (index 6) off by 10: the mean over six is 0.1
  actual[6] = 10.0;
  m.add(filled(0.0), actual, filled(0.0), 1.0);
  EXPECT_NEAR(m.result().mae_rad, 0.1, 1e-12);
  EXPECT_NEAR(m.result().max_abs_err_rad, 0.6, 1e-12);
}

// The arm plays the reference back 50 ms late: the aligned MAE sees no error, the
// same-instant one sees the lag (for a ramp of slope s: s * 50 ms exactly).
TEST(TrialMetrics, PureLagIsInvisibleToTheAlignedMae) {
  const auto desired_at = [](std::size_t k) {
    return filled(0.2 * std::sin(2.0 * std::numbers::pi * static_cast<double>(k) * kPeriodS));
  };
  TrialMetrics m(kJoints, kDelay, kSamples);
  for (int trial = 0; trial < 2; ++trial) {
    m.begin_trial();
    for (std::size_t k = 0; k < kSamples; ++k) {
      const std::size_t global = static_cast<std::size_t>(trial) * kSamples + k;
      const JointVector actual = global >= kDelay ? desired_at(global - kDelay) : desired_at(0);
      m.add(desired_at(global), actual, filled(0.0), 1.0);
    }
    const TrialResult r = m.result();
    EXPECT_NEAR(r.mae_aligned_rad, 0.0, 1e-12) << trial;
    // |sin(x) - sin(x - d)| = 2 |sin(d/2)| |cos(x - d/2)|; d/2 is 12.5 samples, so the 500
    // samples a period sit half a sample off the zeros and the mean of |cos| is exactly
    // 2 / (N sin(pi/N)). Trial 0's first 25 samples compare with the held start instead.
    const double n = 500.0;
    const double expected = 2.0 * 0.2 * std::sin(std::numbers::pi * 0.05) * 2.0 / (n * std::sin(std::numbers::pi / n));
    EXPECT_NEAR(r.mae_rad, expected, trial == 0 ? 2e-3 : 1e-12) << trial;
    EXPECT_GT(r.mae_rad, 0.02);
  }
}

TEST(TrialMetrics, ZeroDelayAlignedEqualsSameInstant) {
  TrialMetrics m(kJoints, 0, kSamples);
  m.begin_trial();
  for (std::size_t k = 0; k < 10; ++k) m.add(filled(0.01 * k), filled(0.0), filled(0.0), 1.0);
  EXPECT_NEAR(m.result().mae_aligned_rad, m.result().mae_rad, 1e-15);
}

TEST(TrialMetrics, TickPercentileIsNearestRank) {
  TrialMetrics m(kJoints, kDelay, 100);
  m.begin_trial();
  for (int k = 1; k <= 100; ++k) m.add(filled(0.0), filled(0.0), filled(0.0), static_cast<double>(k));
  EXPECT_EQ(m.result().tick_p99_us, 99.0);
  std::vector<double> v{5.0, 1.0, 3.0};
  EXPECT_EQ(percentile(v, 0.5), 3.0);
  EXPECT_EQ(percentile(v, 1.0), 5.0);
}

TEST(TrialMetrics, BeginTrialClearsTheSums) {
  TrialMetrics m(kJoints, kDelay, kSamples);
  m.begin_trial();
  m.add(filled(0.0), filled(1.0), filled(3.0), 1.0);
  m.begin_trial();
  m.add(filled(0.0), filled(0.25), filled(0.0), 1.0);
  EXPECT_EQ(m.result().samples, 1u);
  EXPECT_NEAR(m.result().mae_rad, 0.25, 1e-15);
  EXPECT_EQ(m.result().torque_rms_nm, 0.0);
}

}  // namespace
}  // namespace purkinje::app
