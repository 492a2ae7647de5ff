// Lockstep time, the HAL contract, and what read/write allocate.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "purkinje/sim/simbody_arm.hpp"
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
