// Lockstep time, the HAL contract, and what read/write allocate.
#include <cmath>
#include <cstdio>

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

// RK-Merson evaluates the equations 5 times a step. Capped at 1 ms, a 2 ms period is two
// steps, below the stiff hand mode's stability edge (~1.2 ms), where uncapped steps fail
// (11.05 evaluations a period, measured): at most one failed step in 50 periods here.
TEST(Lockstep, CappedStepsMakeAPeriodTwoMersonSteps) {
  SimbodyArm arm(test::baxter_config());
  ASSERT_EQ(arm.config().integrator_max_step_s, 1e-3);
  JointState s;
  arm.read(s);
  JointCommand cmd = hold_command(arm, s.position_rad);
  const JointVector hold = cmd.torque_nm;
  const std::uint64_t before = arm.realizations();
  constexpr int kPeriods = 500;
  for (int k = 0; k < kPeriods; ++k) {
    for (std::size_t j = 0; j < 7; ++j) cmd.torque_nm[j] = hold[j] + 2.0 * std::sin(2.0 * M_PI * 0.5 * k * 0.002);
    ASSERT_TRUE(arm.write(cmd));
  }
  const double per_period = static_cast<double>(arm.realizations() - before) / kPeriods;
  EXPECT_GE(per_period, 10.0);
  EXPECT_LE(per_period, 10.1);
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

// Simbody's integrator may allocate inside stepTo; this measures it (per write) in both
// modes and fails if it grows with time (a leak-like pattern the RT loop could not bear).
TEST(Lockstep, WriteAllocationsAreMeasuredAndBounded) {
  SimbodyArm arm(test::baxter_config());
  JointState s;
  arm.read(s);
  const JointCommand cmd = hold_command(arm, s.position_rad);
  for (int k = 0; k < 50; ++k) arm.write(cmd);  // warm up caches
  std::uint64_t first = 0, second = 0;
  {
    purkinje::test::AllocationGuard guard;
    for (int k = 0; k < 100; ++k) arm.write(cmd);
    first = guard.allocations();
  }
  {
    purkinje::test::AllocationGuard guard;
    for (int k = 0; k < 100; ++k) arm.write(cmd);
    second = guard.allocations();
  }
  RecordProperty("allocations_per_write", std::to_string(static_cast<double>(second) / 100.0));
  std::printf("SimbodyArm::write allocations per call: %.2f\n", static_cast<double>(second) / 100.0);
  EXPECT_LE(second, first + 100) << "allocations grow with simulated time";
}

}  // namespace
}  // namespace purkinje::sim
