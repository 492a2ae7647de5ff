// A point-mass pendulum simulated through SimbodyArm, against closed-form physics.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr double kL = 0.5, kM = 1.0;

ArmConfig rigid_pendulum(const std::string& file) {
  ArmConfig c = test::pendulum_config(test::write_urdf(file, test::pendulum_urdf({kM, kL, 0.0, 50.0})));
  c.sea = {SeaParams{0.0, 0.0, 0.0}};  // rigid joint: the textbook pendulum
  c.integrator_accuracy = 1e-6;
  return c;
}

// Mean period from upward zero crossings of q, linearly interpolated between samples.
double measured_period_s(SimbodyArm& arm, double q0, double duration_s) {
  JointVector q{};
  q[0] = q0;
  arm.reset(q);
  JointCommand zero;
  zero.mode = CommandMode::kTorque;
  zero.dof = 1;
  JointState s;
  arm.read(s);
  double prev_q = s.position_rad[0], prev_t = s.stamp_s;
  std::vector<double> crossings;
  while (s.stamp_s < duration_s) {
    EXPECT_TRUE(arm.write(zero));
    arm.read(s);
    if (prev_q < 0.0 && s.position_rad[0] >= 0.0) {
      crossings.push_back(prev_t + (s.stamp_s - prev_t) * (-prev_q) / (s.position_rad[0] - prev_q));
    }
    prev_q = s.position_rad[0];
    prev_t = s.stamp_s;
  }
  EXPECT_GE(crossings.size(), 2u);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(Pendulum, SmallAngleFrequencyIsSqrtGOverL) {
  SimbodyArm arm(rigid_pendulum("pend_small.urdf"));
  // 0.02 rad: the amplitude correction (1 + q0^2 / 16) is 2.5e-5, under the tolerance.
  const double period = measured_period_s(arm, 0.02, 6.0);
  const double expected = 2.0 * M_PI * std::sqrt(kL / kGravity_m_s2);
  EXPECT_NEAR(period / expected, 1.0, 1e-4) << period << " s vs " << expected << " s";
}

TEST(Pendulum, LargeAnglePeriodIsTheEllipticIntegral) {
  SimbodyArm arm(rigid_pendulum("pend_large.urdf"));
  const double q0 = 2.0;  // rad: 28% slower than the small-angle swing
  const double period = measured_period_s(arm, q0, 6.0);
  const double expected = 4.0 * std::sqrt(kL / kGravity_m_s2) * std::comp_ellint_1(std::sin(q0 / 2.0));
  EXPECT_NEAR(period / expected, 1.0, 1e-4) << period << " s vs " << expected << " s";
}

// The first period after reset() integrates the commanded torque from its first stage on.
// From rest at the bottom, tau over T gives u = tau T / (m L^2); gravity's share of that,
// (g/L) T^2 / 6, is 1.3e-5. A stage left from reset's hold torque (0 here) would lose 8 %.
TEST(Pendulum, FirstPeriodAfterResetIntegratesTheCommandedTorque) {
  SimbodyArm arm(rigid_pendulum("pend_kick.urdf"));
  arm.reset(JointVector{});
  JointCommand kick;
  kick.mode = CommandMode::kTorque;
  kick.dof = 1;
  kick.torque_nm[0] = 1.0;
  ASSERT_TRUE(arm.write(kick));
  JointState s;
  arm.read(s);
  const double accel_rad_s2 = kick.torque_nm[0] / (kM * kL * kL), period_s = 0.002;
  EXPECT_NEAR(s.velocity_rad_s[0] / (accel_rad_s2 * period_s), 1.0, 1e-4);
  EXPECT_NEAR(s.position_rad[0] / (0.5 * accel_rad_s2 * period_s * period_s), 1.0, 1e-4);
}

TEST(Pendulum, SeaPendulumConservesEnergyWithoutDamping) {
  ArmConfig c = test::pendulum_config(test::write_urdf("pend_energy.urdf", test::pendulum_urdf({kM, kL, 0.0, 50.0})));
  c.sea = {SeaParams{843.0, 0.05, 0.0}};  // Baxter shoulder spring, no damper
  // Undamped, this is where ROS2's L-stable step shows its numerical damping: at the default
  // accuracy (3e-3) it loses 4.3e-4 J here, at 1e-4 1.3e-5 J (RK-Merson at 1e-4: 2e-9 J). On
  // the arm every SEA has its damper (zeta ~ 0.35), which dwarfs it.
  c.integrator_accuracy = 1e-4;
  SimbodyArm arm(c);
  JointVector q{};
  q[0] = 1.0;
  arm.reset(q);
  JointCommand zero;  // free rotor: link and rotor trade energy through the spring
  zero.mode = CommandMode::kTorque;
  zero.dof = 1;
  const double e0 = arm.mechanical_energy_j();
  double worst = 0.0;
  for (int k = 0; k < 1500; ++k) {  // 3 s, two swings
    ASSERT_TRUE(arm.write(zero));
    worst = std::max(worst, std::abs(arm.mechanical_energy_j() - e0));
  }
  // Energy scale m g L = 4.9 J; the drift stays below 1e-4 of it (without the rotors' kinetic
  // energy it would be 0.48 J).
  EXPECT_LT(worst, 1e-4 * kM * kGravity_m_s2 * kL) << "drift " << worst << " J";
  // The swing moved: it was not a trivially still state.
  JointState s;
  arm.read(s);
  EXPECT_GT(std::abs(s.position_rad[0] - 1.0), 0.05);
}

}  // namespace
}  // namespace purkinje::sim
