// The command guard alone: what it refuses, and the torque-step bound it enforces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/command_guard.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

constexpr double kPeriodS = 0.002;
// libfranka's kMaxTorqueRate: 1000 N m/s, i.e. 2 N m per 2 ms tick.
constexpr double kRateNmS = 1000.0;
constexpr double kStepNm = kRateNmS * kPeriodS;

hal::MockHardware two_joint_mock(std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque}) {
  return hal::MockHardware(2, {"a", "b"}, JointVector{10.0, 0.0}, true, std::move(modes), kPeriodS);
}

JointCommand torque(double t0, double t1) {
  JointCommand c;
  c.mode = CommandMode::kTorque;
  c.dof = 2;
  c.torque_nm = {t0, t1};
  return c;
}

TEST(CommandGuard, RefusesNonFiniteValues) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  guard.configure({}, hw, kPeriodS);
  const char* reason = "";
  EXPECT_EQ(guard.check(torque(1.0, std::numeric_limits<double>::quiet_NaN()), reason), CommandFault::kNonFinite);
  EXPECT_EQ(guard.check(torque(-std::numeric_limits<double>::infinity(), 0.0), reason), CommandFault::kNonFinite);
  JointCommand position;
  position.mode = CommandMode::kPosition;
  position.dof = 2;
  position.position_rad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(guard.check(position, reason), CommandFault::kNonFinite);
  EXPECT_STREQ(reason, "non-finite position command");
}

TEST(CommandGuard, RefusesTorqueBeyondTheEffortLimitOnly) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  guard.configure({}, hw, kPeriodS);
  const char* reason = "";
  EXPECT_EQ(guard.check(torque(10.0, 0.0), reason), CommandFault::kNone);  // clipped to the limit is fine
  EXPECT_EQ(guard.check(torque(-10.0, 0.0), reason), CommandFault::kNone);
  EXPECT_EQ(guard.check(torque(std::nextafter(10.0, 11.0), 0.0), reason), CommandFault::kOverEffort);
  EXPECT_EQ(guard.check(torque(0.0, 1.0e6), reason), CommandFault::kNone);  // joint b has no limit (0)
  CommandGuardConfig unchecked;
  unchecked.check_effort_limit = false;
  guard.configure(unchecked, hw, kPeriodS);
  EXPECT_EQ(guard.check(torque(11.0, 0.0), reason), CommandFault::kNone);
}

TEST(CommandGuard, RefusesAModeTheHardwareLacksOrAnotherDof) {
  auto hw = two_joint_mock({CommandMode::kTorque});
  CommandGuard guard;
  guard.configure({}, hw, kPeriodS);
  const char* reason = "";
  JointCommand position;
  position.mode = CommandMode::kPosition;
  position.dof = 2;
  EXPECT_EQ(guard.check(position, reason), CommandFault::kBadCommand);
  EXPECT_EQ(guard.check(JointCommand{CommandMode::kNone, 2, {}, {}}, reason), CommandFault::kBadCommand);
  JointCommand three = torque(0.0, 0.0);
  three.dof = 3;
  EXPECT_EQ(guard.check(three, reason), CommandFault::kBadCommand);
}

TEST(CommandGuard, RateLimitMovesEachJointAtMostOneStep) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  guard.configure({kRateNmS, true}, hw, kPeriodS);
  EXPECT_DOUBLE_EQ(guard.max_torque_step_nm(), kStepNm);
  JointCommand command = torque(9.0, -9.0);
  guard.limit_rate(command, torque(1.0, 1.0), JointState{});
  EXPECT_DOUBLE_EQ(command.torque_nm[0], 1.0 + kStepNm);
  EXPECT_DOUBLE_EQ(command.torque_nm[1], 1.0 - kStepNm);
  command = torque(1.5, 0.0);  // within a step: untouched
  guard.limit_rate(command, torque(1.0, 0.5), JointState{});
  EXPECT_DOUBLE_EQ(command.torque_nm[0], 1.5);
  EXPECT_DOUBLE_EQ(command.torque_nm[1], 0.0);
}

TEST(CommandGuard, AfterPositionModeTheStepCountsFromTheMeasuredTorque) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  guard.configure({kRateNmS, true}, hw, kPeriodS);
  JointCommand previous;
  previous.mode = CommandMode::kPosition;
  previous.dof = 2;
  JointState state;
  state.dof = 2;
  state.effort_nm = {3.0, std::numeric_limits<double>::quiet_NaN()};  // joint b's sensor broke
  JointCommand command = torque(-8.0, 8.0);
  guard.limit_rate(command, previous, state);
  EXPECT_DOUBLE_EQ(command.torque_nm[0], 3.0 - kStepNm);
  EXPECT_DOUBLE_EQ(command.torque_nm[1], kStepNm);  // from zero, never NaN
}

TEST(CommandGuard, PositionCommandsAreNotRateLimited) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  guard.configure({kRateNmS, true}, hw, kPeriodS);
  JointCommand command;
  command.mode = CommandMode::kPosition;
  command.dof = 2;
  command.position_rad = {1.0, -1.0};
  guard.limit_rate(command, torque(0.0, 0.0), JointState{});
  EXPECT_EQ(command.position_rad[0], 1.0);
  EXPECT_EQ(command.position_rad[1], -1.0);
}

TEST(CommandGuard, RejectsANegativeRateNamingTheField) {
  auto hw = two_joint_mock();
  CommandGuard guard;
  try {
    guard.configure({-1.0, true}, hw, kPeriodS);
    FAIL() << "a negative rate was accepted";
  } catch (const purkinje::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_torque_rate_nm_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace purkinje
