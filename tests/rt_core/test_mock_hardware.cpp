#include <gtest/gtest.h>

#include <stdexcept>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::hal {
namespace {

constexpr double kPeriodS = 0.002;

MockHardware make_mock(std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque}) {
  return MockHardware(2, {"a", "b"}, JointVector{10.0, 20.0}, true, std::move(modes), kPeriodS);
}

TEST(MockHardware, PositionCommandBecomesStateWithFiniteDifferenceVelocity) {
  MockHardware hw = make_mock();
  JointState s;
  s.position_rad = {0.5, -0.5};
  hw.set_state(s);
  JointCommand cmd;
  cmd.mode = CommandMode::kPosition;
  cmd.dof = 2;
  cmd.position_rad = {0.51, -0.52};
  ASSERT_TRUE(hw.write(cmd));
  JointState out;
  ASSERT_TRUE(hw.read(out));
  EXPECT_EQ(out.dof, 2u);
  EXPECT_DOUBLE_EQ(out.position_rad[0], 0.51);
  EXPECT_NEAR(out.velocity_rad_s[0], 0.01 / kPeriodS, 1e-9);
  EXPECT_NEAR(out.velocity_rad_s[1], -0.02 / kPeriodS, 1e-9);
  EXPECT_DOUBLE_EQ(out.stamp_s, kPeriodS);  // one write, one period
  EXPECT_EQ(hw.writes(), 1u);
  EXPECT_EQ(hw.reads(), 1u);
}

TEST(MockHardware, TorqueCommandBecomesEffort) {
  MockHardware hw = make_mock();
  JointCommand cmd;
  cmd.mode = CommandMode::kTorque;
  cmd.dof = 2;
  cmd.torque_nm = {1.5, -2.5};
  ASSERT_TRUE(hw.write(cmd));
  JointState out;
  ASSERT_TRUE(hw.read(out));
  EXPECT_EQ(out.effort_nm[0], 1.5);
  EXPECT_EQ(out.effort_nm[1], -2.5);
  EXPECT_EQ(out.position_rad[0], 0.0);
}

TEST(MockHardware, RefusesModesItDoesNotOffer) {
  MockHardware hw = make_mock({CommandMode::kTorque});
  EXPECT_FALSE(hw.supports(CommandMode::kPosition));
  EXPECT_TRUE(hw.supports(CommandMode::kTorque));
  JointCommand cmd;
  cmd.mode = CommandMode::kPosition;
  cmd.dof = 2;
  EXPECT_FALSE(hw.write(cmd));
  cmd.mode = CommandMode::kTorque;
  cmd.dof = 3;
  EXPECT_FALSE(hw.write(cmd));
}

TEST(MockHardware, RejectsInconsistentConstruction) {
  EXPECT_THROW(MockHardware(2, {"a"}, JointVector{}), purkinje::ConfigError);
  EXPECT_THROW(MockHardware(kMaxJoints + 1, std::vector<std::string>(kMaxJoints + 1, "j"), JointVector{}),
               purkinje::ConfigError);
  EXPECT_THROW(MockHardware(1, {"a"}, JointVector{}, true, {CommandMode::kTorque}, 0.0), purkinje::ConfigError);
}

}  // namespace
}  // namespace purkinje::hal
