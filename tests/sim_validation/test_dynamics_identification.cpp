// identify_dynamics on arms whose dynamics we chose, logged by our own simulation: the
// friction and the held-out torques come back within what the recording's sampling and the
// acceleration estimate leave, a planar arm's identifiable parameters are the closed-form
// set, and recordings that do not suit the arm are refused with the file and line.
#include "purkinje/sim/dynamics_identification.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "purkinje/sim/identified_chain.hpp"
#include "synthetic_arm.hpp"

namespace purkinje::sim {
namespace {

using ::testing::HasSubstr;

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("purkinje_ident_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Baxter's geometry with dynamics unlike its URDF's: masses and inertias scaled (as the real
// arm's S0 inertia is ~20 % below the URDF's), and friction of the real arm's size.
ArmConfig baxter_truth() {
  ArmConfig c;
  c.urdf_path = PURKINJE_BAXTER_URDF;
  c.sea.assign(7, SeaParams{0.0, 0.0, 0.0});  // rigid: the command is the joint torque
  const Chain urdf = load_urdf_chain(c.urdf_path, c.base_link, c.joints);
  IdentifiedDynamics d;
  d.source = "truth";
  const double scale[7] = {0.8, 0.9, 1.1, 1.15, 0.9, 1.2, 1.1};
  for (std::size_t j = 0; j < 7; ++j) {
    Inertial in = urdf.joints[j].lumped;
    in.mass_kg *= scale[j];
    for (double& v : in.inertia_com_kgm2) v *= scale[j];
    in.com_m[0] += 0.01;  // the COM elsewhere too
    d.links.push_back(in);
  }
  const double viscous[7] = {0.2, 0.3, 0.1, 0.2, 0.05, 0.05, 0.02};
  const double coulomb[7] = {0.4, 0.6, 0.3, 0.3, 0.1, 0.1, 0.05};
  const double offset[7] = {-0.5, -0.5, -0.6, -0.2, 0.15, 0.1, -0.15};
  for (std::size_t j = 0; j < 7; ++j) d.friction.push_back({viscous[j], coulomb[j], 0.05, offset[j]});
  c.dynamics = d;
  return c;
}

// Baxter-sized swings about a pose in the real recordings' workspace.
test::MultiSine baxter_motion(double phase_seed, std::vector<double> frequencies_hz) {
  test::MultiSine m;
  m.centre_rad = {-0.6, -0.6, 0.0, 2.0, 0.0, 0.15, 0.0};
  m.amplitude_rad = {0.5, 0.4, 0.5, 0.5, 0.6, 0.6, 0.8};
  m.frequencies_hz = std::move(frequencies_hz);
  m.phase_seed = phase_seed;
  return m;
}

// Four 10 s recordings of the truth, three fitted and one held out. One test, so the 40 s
// of simulation run once (ctest runs each test in a process of its own).
TEST(BaxterIdentification, TheSimulatedArmComesBackWithinWhatTheDataHides) {
  const ArmConfig truth_arm = baxter_truth();
  std::vector<DynamicsRecording> fit, test;
  const std::vector<std::vector<double>> frequencies = {{0.2, 0.45, 0.9}, {0.25, 0.55, 1.1}, {0.3, 0.7, 0.8},
                                                        {0.22, 0.5, 1.0}};
  for (std::size_t f = 0; f < frequencies.size(); ++f) {
    const std::string path = temp_path("baxter_" + std::to_string(f) + ".csv");
    test::log_simulated_recording(truth_arm, baxter_motion(1.3 * static_cast<double>(f), frequencies[f]), 10.0, path);
    (f + 1 < frequencies.size() ? fit : test).push_back(read_arm_recording_csv(path, truth_arm.joints));
    std::remove(path.c_str());
  }
  ArmConfig urdf_arm;  // what a user has: the URDF, the joints, the spring
  urdf_arm.urdf_path = PURKINJE_BAXTER_URDF;
  const IdentificationReport r = identify_dynamics(fit, test, urdf_arm);
  const MotionSamples held_out = prepare_motion(test.front());

  // The truth's own model, scored on the held-out file, misses by what sampling and the
  // acceleration estimate leave (its floor): all the data cannot tell.
  const ArmModel truth(load_arm_chain(truth_arm), truth_arm.s1_assist, arm_friction(truth_arm));
  const std::vector<JointFit> floor = score_model(truth, {held_out});
  IdentifiedDynamics d = r.dynamics;
  d.source = "identified";
  ArmConfig identified_arm = truth_arm;
  identified_arm.dynamics = d;
  const ArmModel identified(load_arm_chain(identified_arm), truth_arm.s1_assist, arm_friction(identified_arm));
  std::vector<std::vector<double>> by_truth(7), by_identified(7);
  for (std::size_t k = 0; k < held_out.q.size(); ++k) {
    const JointVector a = truth.inverse_dynamics_nm(held_out.q[k], held_out.qdot[k], held_out.qddot[k]);
    const JointVector b = identified.inverse_dynamics_nm(held_out.q[k], held_out.qdot[k], held_out.qddot[k]);
    for (std::size_t j = 0; j < 7; ++j) {
      by_truth[j].push_back(a[j]);
      by_identified[j].push_back(b[j]);
    }
  }
  for (std::size_t j = 0; j < 7; ++j) {
    SCOPED_TRACE(truth_arm.joints[j]);
    // Least squares moves the model by the projection of the data's error on the regressor,
    // never longer than the error: the identified torque lies within the truth's floor of it.
    EXPECT_LT(score_joint(by_identified[j], by_truth[j]).rms_nm, floor[j].rms_nm);
    // So it scores as the truth does (the floor is below 1 % of the recorded torque here),
    EXPECT_LT(r.identified[j].rms_nm, floor[j].rms_nm + 1e-3 * r.recorded_rms_nm[j]);
    EXPECT_LT(floor[j].rms_pct, 1.0);
    // where the URDF it started from misses by the differences chosen, ten times more at least.
    EXPECT_GT(r.urdf_spring[j].rms_nm, 10.0 * r.identified[j].rms_nm);

    // A friction term's error is the data error's projection on its own column (Cauchy-
    // Schwarz): at most floor RMS / column RMS, the column being qdot, tanh(qdot / v) (RMS
    // above 1/2 on these swings) or 1.
    const JointFriction& got = r.dynamics.friction[j];
    const JointFriction& want = truth_arm.dynamics->friction[j];
    EXPECT_DOUBLE_EQ(got.coulomb_velocity_rad_s, want.coulomb_velocity_rad_s);  // cross-validation found it
    double qdot_sq = 0.0;
    for (const JointVector& v : held_out.qdot) qdot_sq += v[j] * v[j];
    const double qdot_rms = std::sqrt(qdot_sq / static_cast<double>(held_out.qdot.size()));
    const double e = floor[j].rms_nm;
    EXPECT_NEAR(got.viscous_nms_per_rad, want.viscous_nms_per_rad, e / qdot_rms);
    EXPECT_NEAR(got.coulomb_nm, want.coulomb_nm, 2.0 * e);
    EXPECT_NEAR(got.offset_nm, want.offset_nm, e);
    EXPECT_EQ(inertial_inconsistency(r.dynamics.links[j]), "");
  }
  EXPECT_TRUE(r.held_out);
  EXPECT_EQ(r.inertial_parameters, 70u);
  EXPECT_EQ(r.friction_parameters, 21u);
  // S0's axis is the fixed vertical: of its link only the inertia about that axis acts.
  EXPECT_THAT(r.no_effect, ::testing::IsSupersetOf({"left_s0 m", "left_s0 mcx", "left_s0 mcy", "left_s0 mcz",
                                                    "left_s0 Ixx", "left_s0 Iyy", "left_s0 Ixy", "left_s0 Ixz",
                                                    "left_s0 Iyz"}));
  EXPECT_THAT(r.no_effect, ::testing::Not(::testing::Contains("left_s0 Izz")));
}

// Two links on parallel horizontal (y) hinges, gravity in their plane, each link a box off
// its axis so no parameter vanishes by symmetry.
std::string planar_urdf() {
  static const std::string path = [] {
    const std::string p = temp_path("planar.urdf");
    std::ofstream(p) << R"(<?xml version="1.0"?>
<robot name="planar">
  <link name="world"/>
  <link name="upper">
    <inertial><origin xyz="0.03 0.01 -0.2"/><mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0.002" iyy="0.028" iyz="0.001" izz="0.004"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.02 -0.01 -0.15"/><mass value="1.0"/>
      <inertia ixx="0.008" ixy="0.0005" ixz="0.001" iyy="0.0075" iyz="0.0003" izz="0.0015"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="world"/><child link="upper"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit effort="100" lower="-3" upper="3" velocity="5"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit effort="100" lower="-3" upper="3" velocity="5"/></joint>
</robot>
)";
    return p;
  }();
  return path;
}

ArmConfig planar_arm() {
  ArmConfig c;
  c.urdf_path = planar_urdf();
  c.base_link = "world";
  c.joints = {"j1", "j2"};
  c.s1_assist.enabled = false;
  c.sea.assign(2, SeaParams{0.0, 0.0, 0.0});
  return c;
}

std::string planar_recording(const std::string& name, double seconds, double phase, double centre_j1 = 0.3,
                             const std::function<double(std::size_t, double)>& sensor_error = nullptr) {
  ArmConfig truth = planar_arm();
  const Chain urdf = load_urdf_chain(truth.urdf_path, truth.base_link, truth.joints);
  truth.dynamics = IdentifiedDynamics{"truth", {urdf.joints[0].lumped, urdf.joints[1].lumped},
                                      {{0.1, 0.3, 0.05, 0.2}, {0.05, 0.2, 0.05, -0.1}}};
  test::MultiSine m;
  m.centre_rad = {centre_j1, 0.5};
  m.amplitude_rad = {0.8, 1.0};
  m.frequencies_hz = {0.3, 0.7, 1.1};
  m.phase_seed = phase;
  const std::string path = temp_path(name);
  test::log_simulated_recording(truth, m, seconds, path, sensor_error);
  return path;
}

TEST(PlanarIdentification, IdentifiesTheClosedFormBaseParametersAndNothingElse) {
  // Closed form (Gautier and Khalil): of 20 parameters two parallel hinges identify six,
  // link 1's inertia about its axis and first moments with link 2's mass lumped in, and
  // link 2's inertia about its axis and first moments. Around a y hinge the inertia's
  // other entries and the first moment along the axis act on nothing; nor does link 1's mass.
  std::vector<DynamicsRecording> fit;
  for (int f = 0; f < 2; ++f) {
    const std::string path = planar_recording("planar_" + std::to_string(f) + ".csv", 8.0, 0.8 * f);
    fit.push_back(read_arm_recording_csv(path, {"j1", "j2"}));
    std::remove(path.c_str());
  }
  const IdentificationReport r = identify_dynamics(fit, {}, planar_arm());
  EXPECT_EQ(r.inertial_parameters, 20u);
  EXPECT_EQ(r.base_parameters, 6u);
  EXPECT_THAT(r.no_effect, ::testing::UnorderedElementsAre("j1 m", "j1 mcy", "j1 Ixx", "j1 Izz", "j1 Ixy", "j1 Ixz",
                                                           "j1 Iyz", "j2 mcy", "j2 Ixx", "j2 Izz", "j2 Ixy", "j2 Ixz",
                                                           "j2 Iyz"));
  EXPECT_FALSE(r.held_out);   // nothing held out: scored on the fitted files
  EXPECT_EQ(r.folds, 6u);     // two files, each cut in thirds
  EXPECT_TRUE(std::isfinite(r.condition_number));
  // Its friction came back as chosen (the Baxter case gives the tolerance's reasoning;
  // a sensor-free planar arm hides even less).
  EXPECT_NEAR(r.dynamics.friction[0].offset_nm, 0.2, 0.02);
  EXPECT_NEAR(r.dynamics.friction[1].coulomb_nm, 0.2, 0.02);
}

TEST(PlanarIdentification, FrictionThatWouldFeedTheSwingIsHeldAtZero) {
  // A sensor reading 0.15 N m s/rad low on j2 makes its true 0.05 look like -0.10: a free
  // fit would return a joint that pushes the swing along. The solve keeps it dissipative.
  std::vector<DynamicsRecording> fit;
  for (int f = 0; f < 2; ++f) {
    const std::string path = planar_recording("planar_lagging_" + std::to_string(f) + ".csv", 8.0, 0.8 * f, 0.3,
                                              [](std::size_t j, double qdot) { return j == 1 ? -0.15 * qdot : 0.0; });
    fit.push_back(read_arm_recording_csv(path, {"j1", "j2"}));
    std::remove(path.c_str());
  }
  const IdentificationReport r = identify_dynamics(fit, {}, planar_arm());
  EXPECT_TRUE(r.constraints_active);
  EXPECT_TRUE(r.solver_converged);
  EXPECT_GE(r.dynamics.friction[1].viscous_nms_per_rad, 0.0);
  EXPECT_LT(r.dynamics.friction[1].viscous_nms_per_rad, 1e-3);  // at the bound, to the barrier's gap
  EXPECT_NEAR(r.dynamics.friction[0].viscous_nms_per_rad, 0.1, 0.02);  // j1, untouched, as chosen
  for (const Inertial& link : r.dynamics.links) EXPECT_EQ(inertial_inconsistency(link), "");
}

std::string identify_error(const std::vector<DynamicsRecording>& fit, const std::vector<DynamicsRecording>& test,
                           const ArmConfig& arm) {
  try {
    identify_dynamics(fit, test, arm);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(IdentificationBadInput, NothingToFitIsRefused) {
  EXPECT_THAT(identify_error({}, {}, planar_arm()), HasSubstr("no recordings to fit"));
}

TEST(IdentificationBadInput, AnglesOutsideTheArmsRangeNameFileLineAndJoint) {
  // j1 swings about 2.5 rad by 0.8: past its 3 rad limit plus the 0.1 rad allowance.
  const std::string path = planar_recording("planar_far.csv", 3.0, 0.0, 2.5);
  const DynamicsRecording rec = read_arm_recording_csv(path, {"j1", "j2"});
  std::remove(path.c_str());
  const std::string what = identify_error({rec}, {}, planar_arm());
  EXPECT_THAT(what, HasSubstr(path + ":"));
  EXPECT_THAT(what, HasSubstr("ang_j1 = 3.1"));
  EXPECT_THAT(what, HasSubstr("outside the arm's range for j1, [-3, 3] rad"));
  EXPECT_THAT(what, HasSubstr("another arm"));
}

TEST(IdentificationBadInput, TooFewSamplesForTheParametersIsRefused) {
  // 1.05 s at 500 Hz keeps 24 samples after 0.5 s trimmed at each end: fewer than 26 parameters.
  const std::string path = planar_recording("planar_short.csv", 1.052, 0.0);
  const DynamicsRecording rec = read_arm_recording_csv(path, {"j1", "j2"});
  std::remove(path.c_str());
  EXPECT_THAT(identify_error({rec}, {}, planar_arm()), HasSubstr("fewer than the 26 parameters to identify"));
}

TEST(IdentificationBadInput, RecordingsOfOtherJointsAreRefused) {
  const std::string path = planar_recording("planar_joints.csv", 2.0, 0.0);
  DynamicsRecording rec = read_arm_recording_csv(path, {"j1", "j2"});
  std::remove(path.c_str());
  DynamicsRecording other = rec;
  other.path = "other.csv";
  other.joints = {"j2", "j1"};
  EXPECT_THAT(identify_error({rec}, {other}, planar_arm()), HasSubstr("other.csv: joints differ"));
}

TEST(IdentificationHoldout, SpreadsTheHeldOutFilesEvenly) {
  EXPECT_EQ(holdout_indices(12, 3), (std::vector<std::size_t>{2, 6, 10}));
  EXPECT_EQ(holdout_indices(4, 1), (std::vector<std::size_t>{2}));
  EXPECT_EQ(holdout_indices(5, 0), (std::vector<std::size_t>{}));
  EXPECT_EQ(holdout_indices(3, 3), (std::vector<std::size_t>{0, 1, 2}));
}

}  // namespace
}  // namespace purkinje::sim
