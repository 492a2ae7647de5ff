// POSITION mode, Baxter-like factory control: the PID must be stable on the springs.
#include <cmath>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr const JointVector& kPose = test::kBaxterPose;
using test::position_command;

TEST(PositionControl, StepResponseSettlesOnEveryJoint) {
  SimbodyArm arm(test::baxter_config());
  arm.reset(kPose);
  JointVector target = kPose;
  constexpr double kStep = 0.1;  // rad, inside every limit from kPose
  for (std::size_t j = 0; j < 7; ++j) target[j] += kStep;
  JointState s;
  JointVector peak{};
  for (int i = 0; i < 1500; ++i) {  // 3 s
    ASSERT_TRUE(arm.write(position_command(target)));
    arm.read(s);
    for (std::size_t j = 0; j < 7; ++j) peak[j] = std::max(peak[j], s.position_rad[j] - kPose[j]);
  }
  for (std::size_t j = 0; j < 7; ++j) {
    // Settled: inside the usual 2% band, and still.
    EXPECT_NEAR(s.position_rad[j], target[j], 0.02 * kStep) << arm.joint_names()[j];
    EXPECT_NEAR(s.velocity_rad_s[j], 0.0, 0.02 * kStep) << arm.joint_names()[j];
    // Overshoot is recorded, not judged: the springs allow every pole zeta >= 0.3 only
    // (37% overshoot alone), and all seven joints step at once and load each other.
    RecordProperty("overshoot_" + arm.joint_names()[j], std::to_string((peak[j] - kStep) / kStep));
  }
}

// Why the defaults are not the maker's Gazebo gains: tuned for a rigid arm, on the
// springs they drive E0, E1 and the wrist into growing oscillation (linear analysis of
// each joint: poles with positive real part); the step never settles.
TEST(PositionControl, GazeboGainsDoNotSettleOnTheSprings) {
  ArmConfig c = test::baxter_config();
  for (const auto& name : c.joints) c.position_gains.push_back(gazebo_position_gains(name));
  SimbodyArm arm(c);
  arm.reset(kPose);
  JointVector target = kPose;
  for (std::size_t j = 0; j < 7; ++j) target[j] += 0.1;
  JointState s;
  double worst_late = 0.0;
  for (int i = 0; i < 1500; ++i) {
    ASSERT_TRUE(arm.write(position_command(target)));
    arm.read(s);
    if (i < 1000) continue;  // the last second
    for (std::size_t j = 2; j < 7; ++j) worst_late = std::max(worst_late, std::abs(s.position_rad[j] - target[j]));
  }
  EXPECT_GT(worst_late, 0.02 * 0.1);  // outside the 2% band the defaults reach
  RecordProperty("gazebo_gains_error_last_second_rad", std::to_string(worst_late));
}

TEST(PositionControl, TracksASlowSinusoid) {
  SimbodyArm arm(test::baxter_config());
  arm.reset(kPose);
  // 0.2 Hz, 0.2 rad: the pace of the paper's slow trajectories; after one period of
  // transient the lag must stay within 10% of the amplitude.
  constexpr double kAmp = 0.2, kHz = 0.2, kDt = 0.002;
  JointState s;
  double worst = 0.0;
  for (int i = 1; i <= 2500; ++i) {  // 5 s
    JointVector target = kPose;
    for (std::size_t j = 0; j < 7; ++j) target[j] += kAmp * std::sin(2 * M_PI * kHz * i * kDt);
    ASSERT_TRUE(arm.write(position_command(target)));
    arm.read(s);
    if (i * kDt < 1.0 / kHz) continue;
    for (std::size_t j = 0; j < 7; ++j) worst = std::max(worst, std::abs(s.position_rad[j] - target[j]));
  }
  EXPECT_LT(worst, 0.1 * kAmp);
  RecordProperty("max_tracking_error_rad", std::to_string(worst));
}

}  // namespace
}  // namespace purkinje::sim
