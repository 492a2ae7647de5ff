// The hold and position controllers, loaded as the app loads them.
#include <gtest/gtest.h>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"

namespace purkinje {
namespace {

const std::string kPluginDir = PURKINJE_TEST_PLUGIN_DIR;
constexpr double kPeriodS = 0.002;

ControllerConfig two_dof_config(std::vector<double> kp, std::vector<double> kd) {
  ControllerConfig config;
  config.dof = 2;
  config.period_s = kPeriodS;
  config.joint_names = {"a", "b"};
  config.effort_limit_nm = {5.0, 5.0};
  config.params.set_numbers("kp", std::move(kp));
  config.params.set_numbers("kd", std::move(kd));
  return config;
}

JointState state_at(double q0, double q1, double qdot0, double qdot1) {
  JointState s;
  s.dof = 2;
  s.position_rad = {q0, q1};
  s.velocity_rad_s = {qdot0, qdot1};
  return s;
}

TEST(HoldController, FirstCommandIsPureDamping) {
  LoadedController hold = LoadedController::load("hold", {kPluginDir});
  hold.configure(two_dof_config({30.0, 40.0}, {1.5, 2.0}));
  const JointState s = state_at(0.4, -0.2, 0.3, -0.1);
  ASSERT_TRUE(hold.controller().activate(s, JointCommand{}));
  JointCommand cmd;
  ASSERT_TRUE(hold.controller().update({0.0, kPeriodS, &s, nullptr}, cmd));
  EXPECT_EQ(cmd.mode, CommandMode::kTorque);
  EXPECT_EQ(cmd.dof, 2u);
  EXPECT_DOUBLE_EQ(cmd.torque_nm[0], -1.5 * 0.3);
  EXPECT_DOUBLE_EQ(cmd.torque_nm[1], -2.0 * -0.1);
}

TEST(HoldController, PdTowardsTheLatchedPositionClippedToTheLimit) {
  LoadedController hold = LoadedController::load("hold", {kPluginDir});
  hold.configure(two_dof_config({30.0, 40.0}, {1.5, 2.0}));
  ASSERT_TRUE(hold.controller().activate(state_at(0.4, -0.2, 0.0, 0.0), JointCommand{}));
  const JointState moved = state_at(0.45, 0.0, 0.2, 0.0);
  JointCommand cmd;
  ASSERT_TRUE(hold.controller().update({0.1, kPeriodS, &moved, nullptr}, cmd));
  EXPECT_DOUBLE_EQ(cmd.torque_nm[0], 30.0 * (0.4 - 0.45) - 1.5 * 0.2);  // -1.8 N m, inside the limit
  EXPECT_DOUBLE_EQ(cmd.torque_nm[1], -5.0);  // 40 * -0.2 = -8 N m clipped to the 5 N m limit
}

TEST(HoldController, RefusesAStateOfAnotherSize) {
  LoadedController hold = LoadedController::load("hold", {kPluginDir});
  hold.configure(two_dof_config({30.0, 30.0}, {1.5, 1.5}));
  JointState s;
  s.dof = 3;
  EXPECT_FALSE(hold.controller().activate(s, JointCommand{}));
}

TEST(PositionController, StreamsTheReferenceThroughTheLoop) {
  hal::MockHardware hw(2, {"a", "b"}, JointVector{5.0, 5.0}, true,
                       {CommandMode::kPosition, CommandMode::kTorque}, kPeriodS);
  LoadedController position = LoadedController::load("position", {kPluginDir});
  ControllerConfig config;
  config.dof = 2;
  position.configure(config);

  struct Ramp final : ReferenceSource {
    void sample(std::uint64_t tick, JointReference& out) noexcept override {
      out = JointReference{};
      out.dof = 2;
      out.position_rad = {0.01 * static_cast<double>(tick), -0.02 * static_cast<double>(tick)};
    }
  } ramp;
  ControlLoop loop(hw, {1.0 / kPeriodS, ClockMode::kLockstep});
  loop.set_reference(&ramp);
  ASSERT_TRUE(loop.set_controller(&position.controller()));
  ASSERT_TRUE(loop.run_ticks(10));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_DOUBLE_EQ(hw.state().position_rad[0], 0.09);
  EXPECT_DOUBLE_EQ(hw.state().position_rad[1], -0.18);
  EXPECT_NEAR(hw.state().velocity_rad_s[0], 0.01 / kPeriodS, 1e-9);
}

}  // namespace
}  // namespace purkinje
