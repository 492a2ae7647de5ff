// The identification regressor Y(q, qdot, qddot): Y pi is the rigid-body inverse dynamics,
// checked against closed form on a pendulum and against ArmModel (Simbody's own inverse
// dynamics) on the Baxter arm.
#include "purkinje/sim/dynamics_regressor.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "purkinje/sim/arm_model.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

const std::vector<std::string> kLeftArm = {"left_s0", "left_s1", "left_e0", "left_e1",
                                           "left_w0", "left_w1", "left_w2"};

JointVector y_times_pi(const DynamicsRegressor& y, const Chain& chain, const JointVector& q, const JointVector& qd,
                       const JointVector& qdd) {
  std::vector<double> rows(y.dof() * y.columns());
  y.evaluate(q, qd, qdd, rows.data());
  JointVector tau{};
  for (std::size_t i = 0; i < y.dof(); ++i) {
    const LinkParameters pi = link_parameters(chain.joints[i].lumped);
    for (std::size_t j = 0; j < y.dof(); ++j)
      for (std::size_t k = 0; k < kParametersPerLink; ++k)
        tau[j] += rows[j * y.columns() + kParametersPerLink * i + k] * pi[k];
  }
  return tau;
}

TEST(DynamicsRegressor, PendulumRowIsMl2QddotPlusMglSinQ) {
  const std::string path = test::write_urdf("regressor_pendulum.urdf", test::pendulum_urdf({}));
  const Chain chain = load_urdf_chain(path, "world", {"hinge"});
  const DynamicsRegressor y(chain);
  ASSERT_EQ(y.columns(), 10u);
  // A point mass m at -L z about a y hinge: tau = m L^2 qddot + m g L sin q, whatever qdot.
  constexpr double kM = 1.0, kL = 0.5;
  for (const double q : {-1.0, 0.3, 2.0}) {
    JointVector qv{}, qd{}, qdd{};
    qv[0] = q;
    qd[0] = 1.7;
    qdd[0] = -0.6;
    const JointVector tau = y_times_pi(y, chain, qv, qd, qdd);
    EXPECT_NEAR(tau[0], kM * kL * kL * qdd[0] + kM * kGravity_m_s2 * kL * std::sin(q), 1e-12) << q;
  }
}

TEST(DynamicsRegressor, TimesTheUrdfParametersIsArmModelsInverseDynamics) {
  const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm);
  const ArmModel model(chain, AssistSpring{.enabled = false});
  const DynamicsRegressor y(chain);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int s = 0; s < 20; ++s) {
    JointVector q{}, qd{}, qdd{};
    for (std::size_t j = 0; j < 7; ++j) {
      const ChainJoint& joint = chain.joints[j];
      q[j] = 0.5 * (joint.lower_rad + joint.upper_rad) + 0.45 * (joint.upper_rad - joint.lower_rad) * unit(random);
      qd[j] = 2.0 * unit(random);
      qdd[j] = 5.0 * unit(random);
    }
    const JointVector expected = model.inverse_dynamics_nm(q, qd, qdd);
    const JointVector tau = y_times_pi(y, chain, q, qd, qdd);
    for (std::size_t j = 0; j < 7; ++j) {
      // ArmModel adds the URDF damping, which the regressor leaves to the friction terms.
      // Two routes through the same double arithmetic on torques of 1-60 N m: rounding, 1e-10.
      EXPECT_NEAR(tau[j] + chain.joints[j].damping_nms_per_rad * qd[j], expected[j], 1e-10) << kLeftArm[j];
    }
  }
}

TEST(DynamicsRegressor, LinkParametersRoundTripTheInertial) {
  const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm);
  for (const ChainJoint& joint : chain.joints) {
    const Inertial back = inertial_from_parameters(link_parameters(joint.lumped));
    EXPECT_NEAR(back.mass_kg, joint.lumped.mass_kg, 1e-15);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(back.com_m[k], joint.lumped.com_m[k], 1e-15);
    // The parallel-axis shift out and back: rounding of m |c|^2 ~ 0.2 kg m^2.
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(back.inertia_com_kgm2[k], joint.lumped.inertia_com_kgm2[k], 1e-14);
  }
}

}  // namespace
}  // namespace purkinje::sim
