// Series elastic actuators: static deflection, saturation, holding the arm.
#include <cmath>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr double kMgl = 1.0 * kGravity_m_s2 * 0.5;  // pendulum m g L, N m

JointCommand torque_command(std::size_t dof, const JointVector& torque_nm) {
  JointCommand c;
  c.mode = CommandMode::kTorque;
  c.dof = dof;
  c.torque_nm = torque_nm;
  return c;
}

// Damped enough (2 N m s/rad on 0.25 kg m^2, zeta ~ 0.9) to settle within the 5 s run.
ArmConfig damped_pendulum(const std::string& file, double effort_nm) {
  return test::pendulum_config(test::write_urdf(file, test::pendulum_urdf({1.0, 0.5, 2.0, effort_nm})));
}

TEST(Sea, HeldTorqueSettlesWithSpringTorqueEqualToIt) {
  SimbodyArm arm(damped_pendulum("sea_static.urdf", 50.0));
  const double k = 843.0;  // default_sea_params for an unnamed joint
  JointVector tau{};
  tau[0] = 2.0;
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(torque_command(1, tau)));
  JointState s;
  arm.read(s);
  // Rotor at rest: spring torque = motor torque; link at rest: m g L sin q = spring torque.
  EXPECT_NEAR(s.effort_nm[0], 2.0, 1e-3);
  EXPECT_NEAR(kMgl * std::sin(s.position_rad[0]), 2.0, 1e-3);
  EXPECT_NEAR(s.effort_nm[0], k * (arm.rotor_position_rad()[0] - s.position_rad[0]), 1e-9);
  EXPECT_NEAR(arm.rotor_position_rad()[0] - s.position_rad[0], 2.0 / k, 1e-6);
  EXPECT_NEAR(s.velocity_rad_s[0], 0.0, 1e-3);
}

TEST(Sea, TorqueSaturatesAtTheUrdfEffortLimit) {
  SimbodyArm arm(damped_pendulum("sea_sat.urdf", 3.0));  // below m g L: cannot lift it level
  EXPECT_DOUBLE_EQ(arm.effort_limit_nm()[0], 3.0);
  JointVector tau{};
  tau[0] = 100.0;
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(torque_command(1, tau)));
  JointState s;
  arm.read(s);
  EXPECT_DOUBLE_EQ(arm.motor_torque_nm()[0], 3.0);
  EXPECT_NEAR(s.effort_nm[0], 3.0, 1e-3);
  EXPECT_NEAR(s.position_rad[0], std::asin(3.0 / kMgl), 1e-3);
  tau[0] = -100.0;
  ASSERT_TRUE(arm.write(torque_command(1, tau)));
  EXPECT_DOUBLE_EQ(arm.motor_torque_nm()[0], -3.0);
}

// reset() leaves the arm in equilibrium when the motors supply the model's holding
// torque, which needs the sim and the model to agree on gravity and the S1 spring.
TEST(Sea, BaxterHeldByTheModelsHoldingTorqueStaysPut) {
  SimbodyArm arm(test::baxter_config());
  const JointVector pose = {0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7, 0.0};
  arm.reset(pose);
  const JointVector hold = arm.model().holding_torque_nm(pose);
  JointState s;
  arm.read(s);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(s.effort_nm[j], hold[j], 1e-9);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(arm.write(torque_command(7, hold)));  // 1 s
  arm.read(s);
  // Integrator error only: far below the 0.1 rad a drop would show.
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(s.position_rad[j], pose[j], 1e-3) << j;
}

TEST(Sea, GravityCompensationInTorqueModeHoldsAZeroCommand) {
  ArmConfig c = test::baxter_config();
  c.gravity_compensation_in_torque_mode = true;
  c.initial_position_rad = {0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7};
  SimbodyArm arm(c);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(arm.write(torque_command(7, JointVector{})));
  JointState s;
  arm.read(s);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(s.position_rad[j], c.initial_position_rad[j], 1e-3) << j;
}

TEST(Sea, BaxterFallsWithoutGravityCompensation) {
  ArmConfig c = test::baxter_config();
  c.initial_position_rad = {0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7};
  SimbodyArm arm(c);
  for (int i = 0; i < 250; ++i) ASSERT_TRUE(arm.write(torque_command(7, JointVector{})));
  JointState s;
  arm.read(s);
  // Half a second unheld: S1 (holding ~ tens of N m) drops by far more than 0.1 rad.
  EXPECT_GT(std::abs(s.position_rad[1] - c.initial_position_rad[1]), 0.1);
}

}  // namespace
}  // namespace purkinje::sim
