// validate_dynamics on a recording synthesised from the model itself plus a known S1
// spring: the validation must find the spring, and nothing else, within the error its
// acceleration estimate makes by construction.
#include "purkinje/sim/dynamics_validation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPeriod_s = 0.01;     // the dataset's 100 Hz
constexpr double kDuration_s = 20.0;
// The real arm's S1 spring as fitted to the dataset. It holds the arm up: positive S1
// lowers the arm, so gravity needs a negative holding torque and the spring supplies
// -(offset + slope q) of it, zero with the arm upright (q_s1 = -1.54 rad). The actuator
// then supplies tau_ID_bare + (offset + slope q).
constexpr double kSpringOffset_nm = 37.3;
constexpr double kSpringSlope_nm_per_rad = 24.3;

// Periods of 5, 2 and 1 s: the dataset's trajectories repeat every 2 to 6 s.
constexpr double kFrequencies_hz[] = {0.2, 0.5, 1.0};

// A pose inside the dataset's workspace and amplitudes a Baxter arm sweeps there.
constexpr double kCentre_rad[7] = {-0.6, -0.6, 0.0, 2.0, 0.0, 0.15, 0.0};
constexpr double kAmplitude_rad[7] = {0.25, 0.2, 0.2, 0.3, 0.3, 0.3, 0.4};

struct Motion {
  JointVector q{}, qdot{}, qddot{};
};

Motion multisine(double t) {
  Motion m;
  for (std::size_t j = 0; j < 7; ++j) {
    m.q[j] = kCentre_rad[j];
    for (std::size_t i = 0; i < 3; ++i) {
      const double w = 2.0 * kPi * kFrequencies_hz[i];
      const double a = kAmplitude_rad[j] / 3.0, phase = 0.7 * static_cast<double>(j + 2 * i);
      m.q[j] += a * std::sin(w * t + phase);
      m.qdot[j] += a * w * std::cos(w * t + phase);
      m.qddot[j] -= a * w * w * std::sin(w * t + phase);
    }
  }
  return m;
}

const AssistSpring kRealSpring{
    .enabled = true, .offset_nm = kSpringOffset_nm, .slope_nm_per_rad = kSpringSlope_nm_per_rad};

double s1_spring_nm(double q_s1) { return kSpringOffset_nm + kSpringSlope_nm_per_rad * q_s1; }

class SyntheticRecording : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> joints = baxter_left_arm_joints();
    std::vector<std::string> urdf_joints;
    for (const auto& j : joints) urdf_joints.push_back("left_" + j);
    const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, kBaxterLeftArmBaseLink, urdf_joints);
    const ArmModel bare(chain, AssistSpring{.enabled = false});

    path_ = (std::filesystem::path(::testing::TempDir()) /
             ("purkinje_synthetic_" + std::to_string(::getpid()) + ".csv")).string();
    std::ofstream out(path_);
    const char* kinds[] = {"ang_left_", "vel_left_", "torq_left_"};
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t j = 0; j < 7; ++j) out << (c + j > 0 ? " " : "") << kinds[c] << joints[j];
    out << "\n";
    out.precision(17);
    const auto n = static_cast<std::size_t>(kDuration_s / kPeriod_s);
    for (std::size_t k = 0; k < n; ++k) {
      const Motion m = multisine(kPeriod_s * static_cast<double>(k));
      JointVector tau = bare.inverse_dynamics_nm(m.q, m.qdot, m.qddot);
      tau[1] += s1_spring_nm(m.q[1]);
      for (std::size_t j = 0; j < 7; ++j) out << (j > 0 ? " " : "") << m.q[j];
      for (std::size_t j = 0; j < 7; ++j) out << " " << m.qdot[j];
      for (std::size_t j = 0; j < 7; ++j) out << " " << tau[j];
      out << "\n";
      // Scales of the analytic bound, over the samples the validation keeps.
      const auto trim =
          static_cast<std::size_t>(std::ceil(AccelerationFilter{}.edge_trim_s / kPeriod_s));
      if (k < trim || k >= n - trim) continue;
      const JointVector tau_dyn = bare.inverse_dynamics_nm(m.q, m.qdot, m.qddot);
      const JointVector tau_static = bare.inverse_dynamics_nm(m.q, JointVector{}, JointVector{});
      for (std::size_t j = 0; j < 7; ++j)
        dynamic_sq_[j] += (tau_dyn[j] - tau_static[j]) * (tau_dyn[j] - tau_static[j]);
      spring_sq_ += s1_spring_nm(m.q[1]) * s1_spring_nm(m.q[1]);
      ++kept_;
    }
  }
  void TearDown() override { std::remove(path_.c_str()); }

  double dynamic_rms_nm(std::size_t j) const { return std::sqrt(dynamic_sq_[j] / kept_); }
  double spring_rms_nm() const { return std::sqrt(spring_sq_ / kept_); }

  // Each sinusoid of frequency f comes out of the estimate scaled by g(f) (the filter's
  // zero-phase gain) and, for the acceleration, by sin(wT)/(wT) (central differences).
  // The torque is affine in the acceleration and at most quadratic in the velocity, so
  // its error is at most about twice the worst relative error times the dynamic torque.
  static double relative_error_bound() {
    const double fc = AccelerationFilter{}.cutoff_hz;
    double worst = 0.0;
    for (const double f : kFrequencies_hz) {
      const double r = std::tan(kPi * f * kPeriod_s) / std::tan(kPi * fc * kPeriod_s);
      const double g = 1.0 / (1.0 + r * r * r * r);
      const double wt = 2.0 * kPi * f * kPeriod_s;
      worst = std::max(worst, 1.0 - g * std::sin(wt) / wt);
    }
    return 2.0 * worst;
  }

  std::string path_;
  double dynamic_sq_[7] = {};
  double spring_sq_ = 0.0;
  double kept_ = 0.0;
};

TEST_F(SyntheticRecording, WithTheSpringEveryJointMatchesWithinTheEstimateError) {
  const DynamicsRecording rec = read_recording_csv(path_, baxter_left_arm_joints());
  const ValidationReport report = validate_dynamics({rec}, PURKINJE_BAXTER_URDF, kRealSpring);
  EXPECT_DOUBLE_EQ(report.sample_period_s, kPeriod_s);
  EXPECT_EQ(report.samples, static_cast<std::size_t>(kept_));
  ASSERT_EQ(report.with_corrections.size(), 7u);
  const double bound = relative_error_bound();
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_LE(report.with_corrections[j].rms_nm, bound * dynamic_rms_nm(j)) << report.joints[j];
  }
  // With the fitted corrections S1 comes within 2 % of its recorded RMS.
  EXPECT_LT(report.with_corrections[1].rms_pct, 2.0);
}

TEST_F(SyntheticRecording, WithoutTheSpringS1IsOffByTheSpringsRms) {
  const DynamicsRecording rec = read_recording_csv(path_, baxter_left_arm_joints());
  const ValidationReport report = validate_dynamics({rec}, PURKINJE_BAXTER_URDF, kRealSpring);
  // bare - recorded = (estimate error) + spring, so by the triangle inequality its RMS is
  // the spring's to within the estimate error (the with-spring residual).
  const double residual_nm = report.with_corrections[1].rms_nm;
  EXPECT_NEAR(report.without_corrections[1].rms_nm, spring_rms_nm(), residual_nm + 1e-12);
  EXPECT_GT(report.without_corrections[1].rms_pct, 10.0 * report.with_corrections[1].rms_pct);
  // The spring acts on S1 alone.
  for (std::size_t j : {0u, 2u, 3u, 4u, 5u, 6u})
    EXPECT_DOUBLE_EQ(report.without_corrections[j].rms_nm, report.with_corrections[j].rms_nm);
}

TEST_F(SyntheticRecording, DisabledSpringMakesBothVariantsTheBareModel) {
  const DynamicsRecording rec = read_recording_csv(path_, baxter_left_arm_joints());
  const ValidationReport report =
      validate_dynamics({rec, rec}, PURKINJE_BAXTER_URDF, AssistSpring{.enabled = false});
  EXPECT_FALSE(report.assist_spring_enabled);
  EXPECT_EQ(report.samples, 2 * static_cast<std::size_t>(kept_));
  EXPECT_DOUBLE_EQ(report.with_corrections[1].rms_nm, report.without_corrections[1].rms_nm);
  EXPECT_NEAR(report.with_corrections[1].rms_nm, spring_rms_nm(),
              relative_error_bound() * dynamic_rms_nm(1));
}

TEST_F(SyntheticRecording, JsonHoldsOneObjectWithTheConfiguredModel) {
  const DynamicsRecording rec = read_recording_csv(path_, baxter_left_arm_joints());
  const ValidationReport report = validate_dynamics({rec}, PURKINJE_BAXTER_URDF, AssistSpring{});
  const std::string json = format_json(report);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
  EXPECT_THAT(json, ::testing::StartsWith("{\"sample_period_s\": 0.01,"));
  EXPECT_THAT(json, ::testing::HasSubstr("\"joints\": {\"s0\": {\"rms_nm\": "));
  EXPECT_THAT(json, ::testing::HasSubstr("\"w2\": {\"rms_nm\": "));
  const std::string table = format_table(report);
  EXPECT_THAT(table, ::testing::HasSubstr("S1 assist spring"));
  EXPECT_THAT(table, ::testing::HasSubstr("\ne1 "));
}

TEST(AssistSpring, HoldsTheArmUp) {
  // Arm straight out (q = 0): gravity pulls S1 towards +q, and the spring must take part
  // of the load, so the holding torque shrinks by the spring's 37.3 N m.
  std::vector<std::string> urdf_joints;
  for (const auto& j : baxter_left_arm_joints()) urdf_joints.push_back("left_" + j);
  const ArmModel model(load_urdf_chain(PURKINJE_BAXTER_URDF, kBaxterLeftArmBaseLink, urdf_joints),
                       kRealSpring);
  const JointVector zero{};
  const double gravity_nm = model.gravity_torque_nm(zero)[1];
  ASSERT_LT(gravity_nm, -kSpringOffset_nm);  // the spring helps, it does not hold it all
  EXPECT_NEAR(model.holding_torque_nm(zero)[1], gravity_nm + kSpringOffset_nm, 1e-9);
  EXPECT_NEAR(model.inverse_dynamics_nm(zero, zero, zero)[1], gravity_nm + kSpringOffset_nm, 1e-9);
}

TEST(ValidateDynamics, RejectsRecordingsAtDifferentRates) {
  DynamicsRecording a, b;
  a.path = "a.csv";
  b.path = "b.csv";
  a.joints = b.joints = baxter_left_arm_joints();
  a.sample_period_s = 0.01;
  b.sample_period_s = 0.002;
  try {
    validate_dynamics({a, b}, PURKINJE_BAXTER_URDF, AssistSpring{});
    FAIL() << "expected an error";
  } catch (const purkinje::RecordingError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("b.csv: sample period"));
  }
}

}  // namespace
}  // namespace purkinje::sim
