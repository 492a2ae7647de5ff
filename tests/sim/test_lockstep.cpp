// Lockstep time, the HAL contract, and what read/write allocate.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/types/error.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

JointCommand hold_command(const SimbodyArm& arm, const JointVector& q) {
  JointCommand c;
  c.mode = CommandMode::kTorque;
  c.dof = arm.dof();
  c.torque_nm = arm.model().holding_torque_nm(q);
  return c;
}

TEST(Lockstep, EachWriteAdvancesExactlyOnePeriod) {
  SimbodyArm arm(test::baxter_config());
  EXPECT_TRUE(arm.steps_time());
  JointState s;
  arm.read(s);
  const double t0 = s.stamp_s;
  const JointCommand cmd = hold_command(arm, s.position_rad);
  JointCommand pos;
  pos.mode = CommandMode::kPosition;
  pos.dof = 7;
  pos.position_rad = s.position_rad;
  for (int k = 1; k <= 200; ++k) {
    ASSERT_TRUE(arm.write(k % 2 ? cmd : pos));  // both modes keep the clock
    arm.read(s);
    // Boundaries are t0 + n * period, so the clock does not drift.
    ASSERT_NEAR(s.stamp_s, t0 + k * 0.002, 1e-12) << "write " << k;
  }
}

// The command the step-count tests hold: the model's holding torque plus 2 N m at 0.5 Hz, or
// the start pose plus 0.1 rad at 0.5 Hz.
double evaluations_per_period(SimbodyArm& arm, CommandMode mode, int periods) {
  JointState s;
  arm.read(s);
  const JointVector q0 = s.position_rad;
  JointCommand cmd = hold_command(arm, q0);
  const JointVector hold = cmd.torque_nm;
  cmd.mode = mode;
  const std::uint64_t before = arm.realizations();
  for (int k = 0; k < periods; ++k) {
    const double wave = std::sin(2.0 * M_PI * 0.5 * k * 0.002);
    for (std::size_t j = 0; j < 7; ++j) {
      cmd.torque_nm[j] = hold[j] + 2.0 * wave;
      cmd.position_rad[j] = q0[j] + 0.1 * wave;
    }
    EXPECT_TRUE(arm.write(cmd));
  }
  return static_cast<double>(arm.realizations() - before) / periods;
}

// ROS2 (the default) holds the stiff hand mode implicitly: a hold of the command is one step
// of two evaluations (torque mode: the 2 ms period; position mode: each of the PID's two 1 ms
// ticks). At most one hold in 50 is split by the error control here.
TEST(Lockstep, Ros2TakesOneStepOfTwoEvaluationsAHold) {
  SimbodyArm torque_arm(test::baxter_config());
  const double torque = evaluations_per_period(torque_arm, CommandMode::kTorque, 500);
  EXPECT_GE(torque, 2.0);
  EXPECT_LE(torque, 2.0 * 1.02);
  SimbodyArm position_arm(test::baxter_config());
  const double position = evaluations_per_period(position_arm, CommandMode::kPosition, 500);
  EXPECT_GE(position, 4.0);
  EXPECT_LE(position, 4.0 * 1.02);
}

// RK-Merson evaluates the equations 5 times a step. Capped at 1 ms, a 2 ms period is two
// steps, below the stiff hand mode's stability edge (~1.2 ms), where uncapped steps fail
// (11.05 evaluations a period, measured): at most one failed step in 50 periods here.
TEST(Lockstep, RkMersonCappedAt1MsMakesAPeriodTwoSteps) {
  ArmConfig c = test::baxter_config();
  c.integrator = "rk_merson";
  c.integrator_accuracy = 1e-4;
  c.integrator_max_step_s = 1e-3;
  SimbodyArm arm(c);
  const double per_period = evaluations_per_period(arm, CommandMode::kTorque, 500);
  EXPECT_GE(per_period, 10.0);
  EXPECT_LE(per_period, 10.1);
}

TEST(Lockstep, RejectsAnUnknownIntegrator) {
  ArmConfig c = test::baxter_config();
  c.integrator = "euler";
  try {
    SimbodyArm arm(c);
    FAIL() << "an unknown integrator was accepted";
  } catch (const purkinje::SimulationError& e) {
    EXPECT_STREQ(e.what(),
                 "ArmConfig.integrator must be \"ros2\", \"rk_merson\" or \"semi_explicit_euler2\", got \"euler\"");
  }
}

TEST(Lockstep, RejectsANonPositiveStepCap) {
  ArmConfig c = test::baxter_config();
  c.integrator_max_step_s = 0.0;
  try {
    SimbodyArm arm(c);
    FAIL() << "a zero step cap was accepted";
  } catch (const purkinje::SimulationError& e) {
    EXPECT_STREQ(e.what(), "ArmConfig.integrator_max_step_s must be > 0 s");
  }
}

TEST(Lockstep, RejectsBadCommandsWithoutStepping) {
  SimbodyArm arm(test::baxter_config());
  JointCommand none;
  none.dof = 7;
  EXPECT_FALSE(arm.write(none));
  JointCommand wrong_dof;
  wrong_dof.mode = CommandMode::kTorque;
  wrong_dof.dof = 6;
  EXPECT_FALSE(arm.write(wrong_dof));
  JointCommand nan;
  nan.mode = CommandMode::kTorque;
  nan.dof = 7;
  nan.torque_nm[2] = std::nan("");
  EXPECT_FALSE(arm.write(nan));
  EXPECT_EQ(arm.time_s(), 0.0);
  EXPECT_TRUE(arm.supports(CommandMode::kTorque));
  EXPECT_TRUE(arm.supports(CommandMode::kPosition));
  EXPECT_FALSE(arm.supports(CommandMode::kNone));
}

TEST(Lockstep, ReadDoesNotAllocate) {
  SimbodyArm arm(test::baxter_config());
  JointState s;
  arm.read(s);
  purkinje::test::AllocationGuard guard;
  for (int k = 0; k < 100; ++k) arm.read(s);
  EXPECT_EQ(guard.allocations(), 0u);
}

// Simbody allocates inside its realizations (its forward dynamics makes temporaries) and in
// RK-Merson's stepTo; this measures it per write in both modes and fails if it grows with
// time (a leak-like pattern the RT loop could not bear). The ROS2 step itself allocates
// nothing: what is left is Simbody's, about 2 an evaluation, plus a mass-matrix refresh
// (calcM) when the arm has moved.
TEST(Lockstep, WriteAllocationsAreMeasuredAndBounded) {
  for (CommandMode mode : {CommandMode::kTorque, CommandMode::kPosition}) {
    SimbodyArm arm(test::baxter_config());
    JointState s;
    arm.read(s);
    JointCommand cmd = hold_command(arm, s.position_rad);
    cmd.mode = mode;
    cmd.position_rad = s.position_rad;
    for (int k = 0; k < 50; ++k) arm.write(cmd);  // warm up caches
    std::uint64_t first = 0, second = 0, evaluations = 0;
    {
      purkinje::test::AllocationGuard guard;
      for (int k = 0; k < 100; ++k) arm.write(cmd);
      first = guard.allocations();
    }
    {
      const std::uint64_t before = arm.realizations();
      purkinje::test::AllocationGuard guard;
      for (int k = 0; k < 100; ++k) arm.write(cmd);
      second = guard.allocations();
      evaluations = arm.realizations() - before;
    }
    const char* name = mode == CommandMode::kTorque ? "torque" : "position";
    RecordProperty(std::string("allocations_per_write_") + name, std::to_string(static_cast<double>(second) / 100.0));
    std::printf("SimbodyArm::write allocations per call, %s mode: %.2f (%.2f evaluations)\n", name,
                static_cast<double>(second) / 100.0, static_cast<double>(evaluations) / 100.0);
    EXPECT_LE(second, first + 100) << "allocations grow with simulated time";
    EXPECT_LE(second, 3 * evaluations) << name;  // ~170 a write before, with RK-Merson
  }
}

}  // namespace
}  // namespace purkinje::sim
