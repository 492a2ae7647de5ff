// `purkinje identify-dynamics` as a user runs it, on a pendulum whose torque is closed form:
// the parameter file it writes loads into the simulated arm, and bad input exits 2 with one
// line naming the file and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::joined;
using purkinje::app::testing::read_text;
using purkinje::app::testing::TempDir;
using Result = purkinje::app::testing::ProgramResult;

Result run(const std::string& args, const TempDir& dir) { return purkinje::app::testing::run_program(args, dir); }

constexpr double kM = 1.0, kL = 0.5, kG = 9.81;

// A point mass on a massless rod about y, and the arm file that names it.
std::string pendulum_arm(const TempDir& dir) {
  dir.write("pendulum.urdf", R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="world"/>
  <link name="bob"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="world"/><child link="bob"/><axis xyz="0 1 0"/>
    <limit effort="50" lower="-3" upper="3" velocity="10"/><dynamics damping="0.7" friction="0"/></joint>
</robot>
)");
  return dir.write("pendulum.yaml", R"(urdf: pendulum.urdf
base_link: world
joints: [hinge]
sea: {stiffness_nm_per_rad: [843], rotor_inertia_kgm2: [0.05], damping_nms_per_rad: [5]}
position_gains: {p: [100], i: [200], d: [5]}
s1_assist_spring: {enabled: false}
)");
}

// 20 s at 100 Hz of q = 0.6 sin(pi t) + 0.3 sin(2.2 pi t + phase) with the torque of the
// bob (I = m L^2 + the bead's 1e-4), gravity and friction 0.1 qdot + 0.2 tanh(qdot / 0.05) + 0.3.
std::string recording(const TempDir& dir, const std::string& name, double phase, std::size_t samples = 2000,
                      const std::string& header = "ang_hinge vel_hinge torq_hinge") {
  std::ofstream out(dir.path() / name);
  out << header << "\n";
  out.precision(17);
  constexpr double kPi = std::numbers::pi;
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    const double q = 0.6 * std::sin(kPi * t) + 0.3 * std::sin(2.2 * kPi * t + phase);
    const double qd = 0.6 * kPi * std::cos(kPi * t) + 0.66 * kPi * std::cos(2.2 * kPi * t + phase);
    const double qdd = -0.6 * kPi * kPi * std::sin(kPi * t) - 1.452 * kPi * kPi * std::sin(2.2 * kPi * t + phase);
    const double tau = (kM * kL * kL + 1e-4) * qdd + kM * kG * kL * std::sin(q) + 0.1 * qd + 0.2 * std::tanh(qd / 0.05) + 0.3;
    out << q << " " << qd << " " << tau << "\n";
  }
  return (dir.path() / name).string();
}

TEST(IdentifyDynamicsProgram, WritesAParameterFileTheSimulatedArmTakes) {
  TempDir dir;
  const std::string arm = pendulum_arm(dir);
  const std::string files = recording(dir, "a.csv", 0.0) + " " + recording(dir, "b.csv", 1.0) + " " +
                            recording(dir, "c.csv", 2.0);
  const std::string out = (dir.path() / "identified.yaml").string();
  const Result r = run("identify-dynamics " + files + " --arm " + arm + " --holdout 1 --out " + out, dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  EXPECT_NE(r.out.find("held out: b.csv"), std::string::npos) << r.out;  // the middle one of three
  EXPECT_NE(r.out.find("wrote " + out), std::string::npos);
  // The URDF's 0.7 N m s/rad damping and no offset miss; the fit finds the friction.
  EXPECT_NE(r.out.find("offset  0.300 N m"), std::string::npos) << r.out;

  dir.write("pendulum_identified.yaml", read_text(arm) + "dynamics: identified.yaml\n");
  const Result sim = run("bench sim --arm " + (dir.path() / "pendulum_identified.yaml").string() +
                             " --seconds 0.05 --runs 1", dir);
  EXPECT_EQ(sim.exit_code, 0) << joined(sim.err_lines);
}

// Exit 2 and one line on stderr holding `message`.
void expect_bad_input(const TempDir& dir, const std::string& args, const std::string& message) {
  const Result r = run("identify-dynamics " + args, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << joined(r.err_lines);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find(message), std::string::npos) << r.err_lines[0];
}

TEST(IdentifyDynamicsProgram, MissingRecordingIsRefused) {
  TempDir dir;
  expect_bad_input(dir, "no_such.csv --arm " + pendulum_arm(dir), "no_such.csv");
}

TEST(IdentifyDynamicsProgram, WrongColumnsAreRefusedNamingTheExpectedOnes) {
  TempDir dir;
  const std::string bad = recording(dir, "bad.csv", 0.0, 2000, "ang_hinge vel_hinge torque_hinge");
  expect_bad_input(dir, bad + " --arm " + pendulum_arm(dir),
                   bad + ":1: missing column 'torq_hinge' (expected header names ang_<joint>, vel_<joint>, "
                         "torq_<joint> for the arm's joints hinge)");
}

TEST(IdentifyDynamicsProgram, TooFewSamplesAreRefused) {
  TempDir dir;
  const std::string few = recording(dir, "few.csv", 0.0, 60);
  expect_bad_input(dir, few + " --arm " + pendulum_arm(dir), few + ": 60 samples leave none after trimming 0.5 s");
}

TEST(IdentifyDynamicsProgram, ARecordingOfAnotherArmIsRefused) {
  TempDir dir;
  // Baxter's columns against the pendulum: its joint is not there.
  const std::string baxter = recording(dir, "baxter.csv", 0.0, 2000, "ang_left_s0 vel_left_s0 torq_left_s0");
  expect_bad_input(dir, baxter + " --arm " + pendulum_arm(dir), "missing column 'ang_hinge'");
  // The pendulum's columns against Baxter: its joints are not there.
  const std::string pendulum = recording(dir, "pendulum.csv", 0.0);
  expect_bad_input(dir, pendulum + " --arm config/arm/baxter_left.yaml", "missing column 'ang_left_s0'");
}

TEST(IdentifyDynamicsProgram, HoldingOutEveryFileIsRefused) {
  TempDir dir;
  const std::string a = recording(dir, "a.csv", 0.0);
  expect_bad_input(dir, a + " --holdout 1 --arm " + pendulum_arm(dir),
                   "--holdout 1: expected fewer than the 1 files given (at least one must be fitted)");
  expect_bad_input(dir, a + " --holdout 1 --test " + a + " --arm " + pendulum_arm(dir),
                   "--holdout and --test: expected one of them, not both");
}

}  // namespace
