#include "purkinje/sim/arm_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "purkinje/types/error.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

const std::vector<std::string> kLeftArm = {"left_s0", "left_s1", "left_e0", "left_e1",
                                           "left_w0", "left_w1", "left_w2"};

ArmModel baxter_model(bool assist = true) {
  AssistSpring spring;
  spring.enabled = assist;
  return ArmModel(load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm), spring);
}

// A pose inside every limit with every joint bent, so no gravity term vanishes by symmetry.
constexpr const JointVector& kPose = test::kBaxterPose;

TEST(ArmModel, GravityTorqueIsTheGradientOfPotentialEnergy) {
  const ArmModel model = baxter_model(false);
  const JointVector g = model.gravity_torque_nm(kPose);
  // Central differences: error ~ h^2 V''' / 6 ~ 1e-10 N m at h = 1e-5 rad; the round-off
  // of V (~1e-14 J) / h adds ~1e-9 N m.
  constexpr double h = 1e-5;
  for (std::size_t j = 0; j < 7; ++j) {
    JointVector plus = kPose, minus = kPose;
    plus[j] += h;
    minus[j] -= h;
    const double dv_dq = (model.potential_energy_j(plus) - model.potential_energy_j(minus)) / (2 * h);
    EXPECT_NEAR(g[j], dv_dq, 1e-7) << kLeftArm[j];
  }
  // S1 carries the whole arm: |G| of order (total mass 19.5 kg) * g * (0.1..0.5 m).
  EXPECT_GT(std::abs(g[1]), 10.0);
}

TEST(ArmModel, PendulumGravityIsMgLSinQ) {
  const std::string path = test::write_urdf("model_pendulum.urdf", test::pendulum_urdf({}));
  AssistSpring none;
  none.enabled = false;
  const ArmModel model(load_urdf_chain(path, "world", {"hinge"}), none);
  for (double q : {-1.0, 0.2, 2.0}) {
    JointVector v{};
    v[0] = q;
    EXPECT_NEAR(model.gravity_torque_nm(v)[0], 1.0 * kGravity_m_s2 * 0.5 * std::sin(q), 1e-12);
    EXPECT_NEAR(model.potential_energy_j(v), -1.0 * kGravity_m_s2 * 0.5 * std::cos(q), 1e-12);
    const auto p = model.end_effector_position_m(v);
    // Rotation about +y carries -z toward -x.
    EXPECT_NEAR(p[0], -0.5 * std::sin(q), 1e-12);
    EXPECT_NEAR(p[2], -0.5 * std::cos(q), 1e-12);
  }
  // Point mass: M = m L^2, so tau = m L^2 qddot + m g L sin q (+ 0 damping).
  JointVector q{}, qd{}, qdd{};
  q[0] = 0.4;
  qd[0] = 1.5;
  qdd[0] = -2.0;
  EXPECT_NEAR(model.inverse_dynamics_nm(q, qd, qdd)[0],
              0.25 * -2.0 + kGravity_m_s2 * 0.5 * std::sin(0.4), 1e-12);
}

TEST(ArmModel, InverseDynamicsAtRestIsGravityMinusAssistSpring) {
  const ArmModel model = baxter_model(true);
  const JointVector g = model.gravity_torque_nm(kPose);
  const JointVector tau = model.inverse_dynamics_nm(kPose, JointVector{}, JointVector{});
  for (std::size_t j = 0; j < 7; ++j) {
    const double assist = j == 1 ? -(37.3 + 24.3 * kPose[1]) : 0.0;  // on the link
    EXPECT_NEAR(tau[j], g[j] - assist, 1e-9) << kLeftArm[j];
    EXPECT_NEAR(model.holding_torque_nm(kPose)[j], g[j] - assist, 1e-9);
  }
}

TEST(ArmModel, InverseDynamicsAddsUrdfDampingAndInertia) {
  const ArmModel model = baxter_model(false);
  JointVector qd{}, qdd{};
  qd[3] = 1.0;  // E1 alone: damping 0.7 N m s/rad * 1 rad/s on E1 itself
  const JointVector moving = model.inverse_dynamics_nm(kPose, qd, qdd);
  const JointVector still = model.inverse_dynamics_nm(kPose, JointVector{}, qdd);
  // The velocity adds 0.7 N m of damping plus Coriolis/centrifugal terms, which at E1
  // itself vanish (a joint's own velocity exerts no centrifugal torque on it: C_jjj = 0).
  EXPECT_NEAR(moving[3] - still[3], 0.7, 1e-9);
  // Mass matrix is positive definite: accelerating a joint needs torque of its sign.
  for (std::size_t j = 0; j < 7; ++j) {
    JointVector a{};
    a[j] = 1.0;
    EXPECT_GT(model.inverse_dynamics_nm(kPose, JointVector{}, a)[j] - still[j], 0.0) << kLeftArm[j];
  }
}

TEST(ArmModel, AssistSpringOnAMissingJointIsAnError) {
  const std::string path = test::write_urdf("model_pendulum2.urdf", test::pendulum_urdf({}));
  EXPECT_THROW(ArmModel(load_urdf_chain(path, "world", {"hinge"})), purkinje::SimulationError);
}

}  // namespace
}  // namespace purkinje::sim
