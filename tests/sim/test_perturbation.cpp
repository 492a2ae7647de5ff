// Perturbations: payload (conical pendulum), elastic band, push (step and sinusoid), block, guide.
#include <cmath>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr const JointVector& kPose = test::kBaxterPose;
using test::position_command;
using test::zero_torque;

// Statics of the rigid pendulum: a horizontal force F at the tip holds it where
// F L cos q = m g L sin q, i.e. tan q = F / (m g). Rigid joint, damped to settle.
ArmConfig pendulum(const std::string& file) {
  ArmConfig c = test::pendulum_config(test::write_urdf(file, test::pendulum_urdf({1.0, 0.5, 2.0, 50.0})));
  c.sea = {SeaParams{0.0, 0.0, 0.0}};
  return c;
}

TEST(Perturbation, PushHoldsThePendulumAtTanQEqualsFOverMg) {
  SimbodyArm arm(pendulum("push.urdf"));
  arm.begin_trial();
  // -x force: the tip of a pendulum rotating about +y moves toward -x for q > 0.
  arm.set_push(Push{{-4.0, 0.0, 0.0}, 0.0, 100.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  JointState s;
  arm.read(s);
  EXPECT_NEAR(s.position_rad[0], std::atan(4.0 / kGravity_m_s2), 1e-3);
  // Outside its window the push is gone: the pendulum swings back toward q = 0.
  arm.set_push(Push{{-4.0, 0.0, 0.0}, 0.0, 0.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  arm.read(s);
  EXPECT_NEAR(s.position_rad[0], 0.0, 1e-3);
}

// Windows are half-open, [start, start + duration): a push opening on a period's boundary
// acts from that boundary on, not in the period it ends. The pendulum hangs at rest, so any
// force shows: the period before ends with it exactly still, the one after does not.
TEST(Perturbation, PushOpeningOnABoundaryActsFromThatBoundaryOn) {
  SimbodyArm arm(pendulum("push_edge.urdf"));
  arm.begin_trial();
  arm.set_push(Push{{-4.0, 0.0, 0.0}, 0.1, 100.0});  // 0.1 s: the end of the 50th period
  JointState s;
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  arm.read(s);
  ASSERT_NEAR(s.stamp_s, 0.1, 1e-12);
  EXPECT_EQ(s.velocity_rad_s[0], 0.0);
  EXPECT_EQ(s.position_rad[0], 0.0);
  ASSERT_TRUE(arm.write(test::zero_torque()));
  arm.read(s);
  // A push of 4 N at 0.5 m on 0.25 kg m^2 for 2 ms: u = 8 rad/s^2 * 2 ms, less damping.
  EXPECT_GT(s.velocity_rad_s[0], 0.5 * 8.0 * 0.002);
}

TEST(Perturbation, BlockStopsTheTipAndReportsTheBalancingForce) {
  SimbodyArm arm(pendulum("block.urdf"));
  JointVector q{};
  q[0] = 0.5;
  arm.reset(q);  // held at 0.5 rad until the first write, then it falls onto the wall
  // Wall at x = -0.1 m facing +x: the tip (x = -L sin q) rests against it near
  // sin q = 0.2; there the wall's force balances gravity: F cos q = m g sin q.
  arm.set_block(Block{{-0.1, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 1e5, 200.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  JointState s;
  arm.read(s);
  const double qs = s.position_rad[0];
  EXPECT_NEAR(std::sin(qs), 0.2, 1e-3);  // penetration m g sin q / k ~ 2e-5 m
  EXPECT_NEAR(arm.contact_force_n(), kGravity_m_s2 * std::tan(qs), 1e-3);
  arm.set_block(std::nullopt);
  ASSERT_TRUE(arm.write(test::zero_torque()));
  EXPECT_EQ(arm.contact_force_n(), 0.0);
}

TEST(Perturbation, ElasticBandPullsTowardItsAnchor) {
  SimbodyArm arm(pendulum("band.urdf"));
  // Zero rest length, anchor 1 m along -x at the bob's rest height: it pulls the bob over.
  arm.set_elastic_band(ElasticBand{{-1.0, 0.0, -0.5}, 20.0, 0.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  JointState s;
  arm.read(s);
  // Moment balance about the hinge: tip p = (-L sin q, 0, -L cos q), force k (a - p),
  // torque_y = (p x F)_y = p_z F_x - p_x F_z = m g L sin q (gravity's restoring moment).
  const double L = 0.5, k = 20.0, q = s.position_rad[0];
  const double px = -L * std::sin(q), pz = -L * std::cos(q);
  const double fx = k * (-1.0 - px), fz = k * (-0.5 - pz);
  EXPECT_NEAR(pz * fx - px * fz, kGravity_m_s2 * L * std::sin(q), 1e-3);
  EXPECT_GT(q, 0.1);  // it did pull the pendulum over
}

TEST(Perturbation, GuideHeldStillPullsLikeAZeroLengthSpringAndReportsItsForce) {
  SimbodyArm arm(pendulum("guide.urdf"));
  arm.begin_trial();
  // A hand resting 1 m along -x at the bob's rest height (from = to) for the whole run: the
  // statics of the elastic band test with zero rest length, k = 20 N/m.
  const std::array<double, 3> hand{-1.0, 0.0, -0.5};
  arm.set_guide(Guide{hand, hand, 0.0, 100.0, 20.0, 1.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  JointState s;
  arm.read(s);
  const double L = 0.5, k = 20.0, q = s.position_rad[0];
  const double px = -L * std::sin(q), pz = -L * std::cos(q);
  const double fx = k * (-1.0 - px), fz = k * (-0.5 - pz);
  EXPECT_NEAR(pz * fx - px * fz, kGravity_m_s2 * L * std::sin(q), 1e-3);
  EXPECT_GT(q, 0.1);
  // At rest the damper carries nothing: |F| = k |hand - tip|. The pull is largest at the
  // start, with the hand 1 m from the tip: the peak.
  EXPECT_NEAR(arm.guide_force_n(), std::hypot(fx, fz), 1e-3);
  const ForceStats& g = arm.interaction_forces().guide;
  EXPECT_EQ(g.acting_samples, 2500u);
  EXPECT_NEAR(g.peak_n, k * 1.0, 0.5);
  EXPECT_LT(g.mean_acting_n(), g.peak_n);
  EXPECT_EQ(arm.interaction_forces().block.acting_samples, 0u);
}

TEST(Perturbation, GuideActsOnlyInItsWindowAndItsHandMovesAlongThePath) {
  SimbodyArm arm(pendulum("guide_window.urdf"));
  arm.begin_trial();
  // Window [0.201 s, 0.401 s), off the 2 ms grid: periods 101..200 of the first 250.
  arm.set_guide(Guide{{-0.2, 0.0, -0.5}, {0.2, 0.0, -0.5}, 0.201, 0.2, 50.0, 0.0});
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  EXPECT_EQ(arm.interaction_forces().guide.acting_samples, 0u);  // t = 0.2 s: not yet
  // At 0.202 s the hand has moved 0.4 m * 1 ms / 0.2 s = 2 mm along the path toward the bob
  // (at rest at x = 0 until the pull began 1 ms ago): k * 0.198 m = 9.9 N, not the start's 10 N.
  ASSERT_TRUE(arm.write(test::zero_torque()));
  EXPECT_NEAR(arm.guide_force_n(), 50.0 * 0.198, 0.02);
  for (int i = 101; i < 250; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  EXPECT_EQ(arm.guide_force_n(), 0.0);  // t = 0.5 s: the hand let go at 0.401 s
  EXPECT_EQ(arm.interaction_forces().guide.acting_samples, 100u);
  arm.begin_trial();  // a new trial's statistics start empty
  EXPECT_EQ(arm.interaction_forces().guide.acting_samples, 0u);
  EXPECT_EQ(arm.interaction_forces().guide.peak_n, 0.0);
}

TEST(Perturbation, BlockForceStatisticsFollowTheContact) {
  SimbodyArm arm(pendulum("block_stats.urdf"));
  JointVector q{};
  q[0] = 0.5;
  arm.reset(q);
  arm.begin_trial();
  arm.set_block(Block{{-0.1, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 1e5, 200.0});
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(test::zero_torque()));
  const ForceStats& b = arm.interaction_forces().block;
  // It falls for a while before it touches, then stays on the wall: in contact at the end,
  // the impact's peak above the resting force, the resting force m g tan q.
  EXPECT_GT(b.acting_samples, 0u);
  EXPECT_LT(b.acting_samples, 2500u);
  EXPECT_GE(b.peak_n, arm.contact_force_n());
  EXPECT_GT(arm.contact_force_n(), 0.0);
  EXPECT_EQ(arm.interaction_forces().push.acting_samples, 0u);
}

// A shaker at the tip of the damped pendulum (J = m L^2 = 0.25 kg m^2, gravity's stiffness
// m g L, damping c = 2 N m s/rad): past the transient, the small-angle steady state has the
// amplitude F L / |m g L - J w^2 + j c w| (linear forced oscillator).
TEST(Perturbation, SinusoidalPushDrivesThePendulumAtTheForcedOscillatorsAmplitude) {
  SimbodyArm arm(pendulum("shaker.urdf"));
  arm.begin_trial();
  constexpr double kForceN = 0.2, kHz = 1.0, kL = 0.5, kJ = 0.25, kC = 2.0;
  arm.set_push(Push{{kForceN, 0.0, 0.0}, 0.0, 100.0, kHz});
  const double w = 2.0 * M_PI * kHz;
  const double want_rad = kForceN * kL / std::hypot(kGravity_m_s2 * kL - kJ * w * w, kC * w);
  // The transient decays as exp(-c t / 2J) = exp(-4 t): 5 s leave e^-20. Then 3 whole periods.
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(arm.write(zero_torque()));
  double re = 0.0, im = 0.0;
  JointState s;
  constexpr int kSamples = 1500;
  for (int i = 0; i < kSamples; ++i) {
    ASSERT_TRUE(arm.write(zero_torque()));
    arm.read(s);
    re += s.position_rad[0] * std::cos(w * s.stamp_s) * 2.0 / kSamples;
    im += s.position_rad[0] * std::sin(w * s.stamp_s) * 2.0 / kSamples;
  }
  EXPECT_NEAR(std::hypot(re, im), want_rad, 0.01 * want_rad);
  // The push's statistics see the sinusoid: its peak F, and a mean |F| of 2F/pi over whole periods.
  const ForceStats& p = arm.interaction_forces().push;
  EXPECT_NEAR(p.peak_n, kForceN, 1e-3 * kForceN);
  EXPECT_NEAR(p.mean_acting_n(), 2.0 * kForceN / M_PI, 0.01 * kForceN);
}

// The contact of a pendulum that falls onto a wall and stays there: its first 0.5 s hold the
// impact, after them it rests on the wall with the force that balances gravity, m g tan q.
TEST(Perturbation, BlockContactSplitsTheImpactFromTheForceItHoldsAfterHalfASecond) {
  SimbodyArm arm(pendulum("block_contact.urdf"));
  JointVector q{};
  q[0] = 0.5;
  arm.reset(q);
  arm.begin_trial();
  EXPECT_LT(arm.interaction_forces().block_contact.onset_s, 0.0);
  arm.set_block(Block{{-0.1, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 1e5, 200.0});
  double first_contact_s = -1.0;
  for (int i = 0; i < 2500; ++i) {
    ASSERT_TRUE(arm.write(zero_torque()));
    if (first_contact_s < 0.0 && arm.contact_force_n() > 0.0) first_contact_s = arm.trial_time_s();
  }
  const ContactStats& c = arm.interaction_forces().block_contact;
  EXPECT_NEAR(c.onset_s, first_contact_s, 1e-9);
  EXPECT_EQ(c.transient_peak_n, arm.interaction_forces().block.peak_n);  // the impact comes first
  JointState s;
  arm.read(s);
  const double resting_n = kGravity_m_s2 * std::tan(s.position_rad[0]);
  EXPECT_NEAR(c.quasi_static_n, resting_n, 0.02 * resting_n);
  EXPECT_GE(c.quasi_static_peak_n, c.quasi_static_n);
  EXPECT_GT(c.transient_peak_n, c.quasi_static_peak_n);
}

// A wall that appears at start_s (an unexpected obstacle): the pendulum swings through its plane
// untouched before, and the contact starts at the first sample from start_s on, already in it.
TEST(Perturbation, BlockActsOnlyFromItsStart) {
  SimbodyArm arm(pendulum("block_contact.urdf"));
  JointVector q{};
  q[0] = 0.5;
  arm.reset(q);
  arm.begin_trial();
  constexpr double kStartS = 0.6;
  arm.set_block(Block{{-0.1, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 1e5, 200.0, kStartS});
  for (int i = 0; i < 500; ++i) {
    ASSERT_TRUE(arm.write(zero_torque()));
    if (arm.trial_time_s() < kStartS - 1e-9) {
      ASSERT_EQ(arm.contact_force_n(), 0.0) << arm.trial_time_s();
    }
  }
  const ContactStats& c = arm.interaction_forces().block_contact;
  EXPECT_NEAR(c.onset_s, kStartS, 2e-3 + 1e-9);  // the first sample at or after the start
  EXPECT_GT(c.transient_peak_n, 0.0);
}

// A hand that pulls the still pendulum along y, the hinge's axis: the pull has no moment about
// the hinge, the bob stays put and takes no work; the person's work is the grip's spring energy
// k d^2 / 2 plus its damper's loss b v d at the hand's speed v = d / T.
TEST(Perturbation, GuideWorkIsTheGripsEnergyWhenTheArmCannotFollow) {
  SimbodyArm arm(pendulum("guide_work.urdf"));
  arm.begin_trial();
  const std::array<double, 3> tool = arm.end_effector_position_m();
  constexpr double kD = 0.1, kT = 1.0, kK = 200.0, kB = 10.0;
  arm.set_guide(Guide{tool, {tool[0], tool[1] + kD, tool[2]}, 0.0, kT, kK, kB});
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(arm.write(zero_torque()));
  const GuideWork& w = arm.interaction_forces().guide_work;
  const double want_j = 0.5 * kK * kD * kD + kB * (kD / kT) * kD;
  // The rectangle rule at 2 ms over a pull that grows linearly: off by k d^2 / (2 * 500).
  EXPECT_NEAR(w.person_j, want_j, kK * kD * kD / 500.0);
  EXPECT_NEAR(w.arm_j, 0.0, 1e-9);
}

TEST(Perturbation, PayloadKeepsTheArmStateAndLoadsTheArm) {
  SimbodyArm arm(test::baxter_config());
  arm.reset(kPose);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(arm.write(position_command(kPose)));
  JointState before;
  arm.read(before);
  const auto ee_before = arm.end_effector_position_m();
  arm.set_payload(Payload{0.5, 0.3});
  JointState after;
  arm.read(after);
  EXPECT_EQ(after.stamp_s, before.stamp_s);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(after.position_rad[j], before.position_rad[j]);
  EXPECT_EQ(arm.end_effector_position_m(), ee_before);
  // Hanging still, the 0.5 kg bob adds its weight 4.9 N to the tool; the position loop
  // then holds the arm with a heavier S1 torque once it settles.
  for (int i = 0; i < 1500; ++i) ASSERT_TRUE(arm.write(position_command(kPose)));
  arm.read(after);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(after.position_rad[j], kPose[j], 0.02);
  EXPECT_GT(std::abs(after.effort_nm[1] - before.effort_nm[1]), 0.5);
  arm.set_payload(std::nullopt);
  ASSERT_TRUE(arm.write(position_command(kPose)));
}

}  // namespace
}  // namespace purkinje::sim
