// Identified dynamics in the simulated arm: the friction dissipates what it should on a free
// swing, viscous decay matches its closed form, identified inertia and offsets replace the
// URDF's in both the simulation and its model, and bad parameter sets are refused.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "purkinje/sim/identified_chain.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/types/error.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr double kM = 1.0, kL = 0.5;

// The pendulum on a rigid joint, its URDF inertia kept, with `friction`.
ArmConfig pendulum_with(const JointFriction& friction, const std::string& file, double mass_kg = kM) {
  ArmConfig c = test::pendulum_config(test::write_urdf(file, test::pendulum_urdf({kM, kL, 0.0, 50.0})));
  c.sea = {SeaParams{0.0, 0.0, 0.0}};
  c.integrator_accuracy = 1e-6;
  Inertial bob;
  bob.mass_kg = mass_kg;
  bob.com_m = {0.0, 0.0, -kL};
  // A point mass is no rigid body (zero inertia about its COM): a bead of radius 1 mm.
  const double bead = 0.4 * mass_kg * 1e-6;
  bob.inertia_com_kgm2 = {bead, bead, bead, 0.0, 0.0, 0.0};
  c.dynamics = IdentifiedDynamics{"test", {bob}, {friction}};
  return c;
}

TEST(JointFriction, FreeSwingLosesTheWorkOfItsFriction) {
  const JointFriction f{.viscous_nms_per_rad = 0.05, .coulomb_nm = 0.1, .coulomb_velocity_rad_s = 0.05,
                        .offset_nm = 0.2};
  SimbodyArm arm(pendulum_with(f, "friction_swing.urdf"));
  JointVector q0{};
  q0[0] = 1.0;
  arm.reset(q0);
  const double e0 = arm.mechanical_energy_j();
  JointState s;
  arm.read(s);
  // The dissipated power (viscous qdot + Coulomb tanh(qdot / v)) qdot, by the trapezoid rule.
  const auto power = [&](double qdot) { return (f.viscous_nms_per_rad * qdot + f.coulomb_nm * std::tanh(qdot / f.coulomb_velocity_rad_s)) * qdot; };
  double previous = power(s.velocity_rad_s[0]), work_j = 0.0;
  for (int k = 0; k < 1500; ++k) {  // 3 s, two swings
    ASSERT_TRUE(arm.write(test::zero_torque()));
    arm.read(s);
    const double now = power(s.velocity_rad_s[0]);
    work_j += 0.5 * (previous + now) * 0.002;
    previous = now;
  }
  const double lost_j = e0 - arm.mechanical_energy_j();
  // The swing lost a good part of its 2.3 J: the check is not of a trivially small number.
  EXPECT_GT(lost_j, 0.5);
  // Budget: the integrator's drift at accuracy 1e-6 (below 1e-4 m g L, the SEA pendulum's
  // bound) plus the trapezoid's error, (w dt)^2 / 12 ~ 7e-6 of the work at w = sqrt(g / L).
  EXPECT_NEAR(lost_j, work_j, 1e-4 * kM * kGravity_m_s2 * kL + 1e-5 * work_j) << "lost " << lost_j << " J";
}

TEST(JointFriction, OffsetAloneIsConservative) {
  // A constant load torque has the potential offset * q: the energy that counts it stays put.
  SimbodyArm arm(pendulum_with(JointFriction{.offset_nm = 0.5}, "friction_offset.urdf"));
  JointVector q0{};
  q0[0] = 1.0;
  arm.reset(q0);
  const double e0 = arm.mechanical_energy_j();
  for (int k = 0; k < 1500; ++k) ASSERT_TRUE(arm.write(test::zero_torque()));
  EXPECT_LT(std::abs(arm.mechanical_energy_j() - e0), 1e-4 * kM * kGravity_m_s2 * kL);
}

TEST(JointFriction, ViscousSwingDecaysAtItsClosedFormRate) {
  // Small swings of I qddot + c qdot + m g L q = 0 shrink by exp(-c / (2 I)) per second.
  constexpr double kViscous = 0.02;
  SimbodyArm arm(pendulum_with(JointFriction{.viscous_nms_per_rad = kViscous}, "friction_decay.urdf"));
  JointVector q0{};
  q0[0] = 0.02;
  arm.reset(q0);
  JointState s;
  std::vector<double> peaks_t, peaks_q;
  double q_prev2 = 0.0, q_prev = q0[0], t_prev = 0.0;
  for (int k = 0; k < 2500; ++k) {  // 5 s
    ASSERT_TRUE(arm.write(test::zero_torque()));
    arm.read(s);
    if (k > 0 && q_prev > q_prev2 && q_prev >= s.position_rad[0]) {
      peaks_t.push_back(t_prev);
      peaks_q.push_back(q_prev);
    }
    q_prev2 = q_prev;
    q_prev = s.position_rad[0];
    t_prev = s.stamp_s;
  }
  ASSERT_GE(peaks_q.size(), 3u);
  const double inertia = kM * kL * kL + 0.4 * kM * 1e-6;
  const double measured = std::log(peaks_q.front() / peaks_q.back()) / (peaks_t.back() - peaks_t.front());
  // A peak read off 2 ms samples sits within (w dt)^2 / 8 = 4e-5 of its height (w = 4.4 rad/s).
  EXPECT_NEAR(measured, kViscous / (2.0 * inertia), 1e-4 / (peaks_t.back() - peaks_t.front()));
}

TEST(JointFriction, IdentifiedInertiaAndOffsetReplaceTheUrdfsInSimAndModel) {
  // Twice the URDF's mass, and an offset: the model holds the arm with 2 m g L sin q + offset,
  // and the simulation, commanded that, stays where it was put.
  SimbodyArm arm(pendulum_with(JointFriction{.offset_nm = 0.3}, "friction_identified.urdf", 2.0 * kM));
  JointVector q{};
  q[0] = 0.7;
  EXPECT_NEAR(arm.model().holding_torque_nm(q)[0], 2.0 * kM * kGravity_m_s2 * kL * std::sin(0.7) + 0.3, 1e-9);
  EXPECT_EQ(arm.model().chain().joints[0].damping_nms_per_rad, 0.0);  // the friction replaces the damping
  arm.reset(q);
  JointCommand hold = test::zero_torque();
  hold.torque_nm[0] = arm.model().holding_torque_nm(q)[0];
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(arm.write(hold));
  JointState s;
  arm.read(s);
  // Held still: only the integrator's error (accuracy 1e-6 of a 1 s run) moves it.
  EXPECT_NEAR(s.position_rad[0], 0.7, 1e-6);
}

TEST(JointFriction, ArmModelAddsTheFrictionToInverseDynamics) {
  const JointFriction f{.viscous_nms_per_rad = 0.3, .coulomb_nm = 0.5, .coulomb_velocity_rad_s = 0.1, .offset_nm = -0.2};
  const ArmConfig c = pendulum_with(f, "friction_model.urdf");
  const ArmModel with(load_arm_chain(c), c.s1_assist, arm_friction(c));
  const ArmModel without(load_arm_chain(c), c.s1_assist);
  JointVector q{}, qd{}, qdd{};
  q[0] = 0.4;
  qd[0] = 0.05;
  qdd[0] = 1.0;
  const double expected = 0.3 * 0.05 + 0.5 * std::tanh(0.05 / 0.1) - 0.2;
  EXPECT_NEAR(with.inverse_dynamics_nm(q, qd, qdd)[0] - without.inverse_dynamics_nm(q, qd, qdd)[0], expected, 1e-12);
}

TEST(JointFriction, UnphysicalParameterSetsAreRefusedNamingTheJoint) {
  const Chain chain = load_urdf_chain(test::write_urdf("friction_refused.urdf", test::pendulum_urdf({})), "world", {"hinge"});
  ArmConfig c = pendulum_with(JointFriction{}, "friction_refused.urdf");
  const auto refusal = [&](const IdentifiedDynamics& d) {
    try {
      with_identified_dynamics(chain, d);
    } catch (const SimulationError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  IdentifiedDynamics d = *c.dynamics;
  d.source = "bob.yaml";
  IdentifiedDynamics rod = d;  // Ixx beyond Iyy + Izz: no body has it
  rod.links[0].inertia_com_kgm2 = {0.3, 0.1, 0.1, 0.0, 0.0, 0.0};
  EXPECT_NE(refusal(rod).find("bob.yaml: links[0] (hinge): not a rigid body"), std::string::npos) << refusal(rod);
  IdentifiedDynamics massless = d;
  massless.links[0].mass_kg = 0.0;
  EXPECT_NE(refusal(massless).find("the mass must be > 0 kg"), std::string::npos);
  IdentifiedDynamics pushing = d;  // negative viscous friction would feed the swing energy
  pushing.friction[0].viscous_nms_per_rad = -0.1;
  EXPECT_NE(refusal(pushing).find("friction of hinge"), std::string::npos);
  IdentifiedDynamics short_list = d;
  short_list.friction.clear();
  EXPECT_NE(refusal(short_list).find("one link and one friction entry per joint (1)"), std::string::npos);
}

}  // namespace
}  // namespace purkinje::sim
