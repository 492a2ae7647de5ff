// An arm's `dynamics:` key and the parameter file identify-dynamics writes: a round trip
// through the writer and the reader, and each refusal naming file:line:col and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "config/arm_config_file.hpp"
#include "purkinje/sim/dynamics_identification.hpp"
#include "purkinje/types/error.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

using testing::read_text;
using testing::TempDir;

const std::string kArm = std::string(PURKINJE_SOURCE_DIR) + "/config/arm/baxter_left.yaml";

// A report as identify-dynamics makes one: the URDF's links, friction of Baxter's size.
sim::IdentificationReport report() {
  sim::IdentificationReport r;
  const sim::ArmConfig arm;
  r.joints = arm.joints;
  r.spring = arm.s1_assist;
  const sim::Chain chain = sim::load_urdf_chain(std::string(PURKINJE_SOURCE_DIR) + "/config/baxter/baxter.urdf",
                                                arm.base_link, arm.joints);
  for (std::size_t j = 0; j < 7; ++j) {
    r.dynamics.links.push_back(chain.joints[j].lumped);
    r.dynamics.friction.push_back({0.01 * static_cast<double>(j), 0.1 + 0.05 * static_cast<double>(j), 0.05,
                                   -0.5 + 0.1 * static_cast<double>(j)});
  }
  r.recorded_rms_nm.assign(7, 1.0);
  r.urdf = r.urdf_spring = r.identified = std::vector<sim::JointFit>(7);
  r.fit_files = {"/somewhere/a.csv"};
  return r;
}

// The Baxter arm file, absolute URDF path, naming the parameter file `identified.yaml` beside it.
std::string arm_with_dynamics(const TempDir& dir, const std::string& parameters) {
  std::string arm = read_text(kArm);
  arm.replace(arm.find("urdf: ../baxter/"), 16, "urdf: " + std::string(PURKINJE_SOURCE_DIR) + "/config/baxter/");
  const auto at = arm.find("\ndynamics:");
  if (at != std::string::npos) arm.erase(at, arm.find('\n', at + 1) - at);
  dir.write("identified.yaml", parameters);
  return dir.write("arm.yaml", arm + "\ndynamics: identified.yaml\n");
}

std::string parameters_with(const std::string& from, const std::string& to) {
  std::string text = sim::format_identified_dynamics_yaml(report(), kArm);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string load_error(const std::string& arm_path) {
  try {
    load_arm_config(arm_path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(IdentifiedDynamicsFile, RoundTripsThroughTheArmFile) {
  TempDir dir;
  const sim::IdentificationReport r = report();
  const sim::ArmConfig arm = load_arm_config(arm_with_dynamics(dir, sim::format_identified_dynamics_yaml(r, kArm)));
  ASSERT_TRUE(arm.dynamics);
  EXPECT_EQ(arm.dynamics->source, (dir.path() / "identified.yaml").string());
  ASSERT_EQ(arm.dynamics->links.size(), 7u);
  // Written with 8 significant digits: back to 5e-8 of each value.
  const auto near = [](double a, double b) { return std::abs(a - b) <= 5e-8 * std::abs(b) + 1e-300; };
  for (std::size_t j = 0; j < 7; ++j) {
    const sim::Inertial& got = arm.dynamics->links[j];
    const sim::Inertial& want = r.dynamics.links[j];
    EXPECT_TRUE(near(got.mass_kg, want.mass_kg)) << j;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(near(got.com_m[k], want.com_m[k])) << j << " " << k;
    for (std::size_t k = 0; k < 6; ++k) EXPECT_TRUE(near(got.inertia_com_kgm2[k], want.inertia_com_kgm2[k])) << j;
    const sim::JointFriction& f = arm.dynamics->friction[j];
    EXPECT_TRUE(near(f.viscous_nms_per_rad, r.dynamics.friction[j].viscous_nms_per_rad)) << j;
    EXPECT_TRUE(near(f.coulomb_nm, r.dynamics.friction[j].coulomb_nm)) << j;
    EXPECT_TRUE(near(f.coulomb_velocity_rad_s, 0.05)) << j;
    EXPECT_TRUE(near(f.offset_nm, r.dynamics.friction[j].offset_nm)) << j;
  }
  // The file names its recordings by file name only: no folder of the machine it was made on.
  EXPECT_EQ(read_text((dir.path() / "identified.yaml").string()).find("/somewhere"), std::string::npos);
}

// The shipped arms: baxter_left.yaml keeps the URDF's dynamics (every published figure is on it),
// baxter_left_identified.yaml is the same arm with the identified ones, and nothing else differs.
TEST(IdentifiedDynamicsFile, BaxterShipsTheIdentifiedArmBesideTheUrdfOne) {
  const std::string identified_arm = std::string(PURKINJE_SOURCE_DIR) + "/config/arm/baxter_left_identified.yaml";
  EXPECT_FALSE(load_arm_config(kArm).dynamics);
  const sim::ArmConfig arm = load_arm_config(identified_arm);
  ASSERT_TRUE(arm.dynamics);
  EXPECT_EQ(std::filesystem::path(arm.dynamics->source).lexically_normal(),
            std::filesystem::path(PURKINJE_SOURCE_DIR + std::string("/config/arm/identified/baxter_left.yaml"))
                .lexically_normal());
  EXPECT_EQ(arm.dynamics->links.size(), 7u);
  EXPECT_EQ(arm.dynamics->friction.size(), 7u);
  // Line for line the URDF arm but for the first (what the file is) and the dynamics paragraph.
  const auto body = [](std::string text) {
    text.erase(0, text.find('\n'));
    const auto at = text.find("\n# Inertia and joint friction identified");
    if (at != std::string::npos) text.erase(at, text.find("\ndynamics: ") - at);
    const auto key = text.find("\ndynamics: ");
    if (key != std::string::npos) text.erase(key, text.find('\n', key + 1) - key + 1);
    return text;
  };
  EXPECT_EQ(body(read_text(identified_arm)), body(read_text(kArm)));
}

TEST(IdentifiedDynamicsFile, MissingFileIsRefusedAtTheArmsKey) {
  TempDir dir;
  const std::string arm = arm_with_dynamics(dir, "");
  std::filesystem::remove(dir.path() / "identified.yaml");
  const std::string what = load_error(arm);
  EXPECT_NE(what.find(arm + ":"), std::string::npos) << what;
  EXPECT_NE(what.find(": dynamics: expected an existing file written by `purkinje identify-dynamics`"), std::string::npos)
      << what;
}

void expect_refused(const std::string& from, const std::string& to, const std::string& message) {
  TempDir dir;
  const std::string what = load_error(arm_with_dynamics(dir, parameters_with(from, to)));
  EXPECT_EQ(what.rfind((dir.path() / "identified.yaml").string() + ":", 0), 0u) << what;
  EXPECT_NE(what.find(message), std::string::npos) << what;
}

TEST(IdentifiedDynamicsFile, OtherJointsAreRefused) {
  expect_refused("joints: [left_s0,", "joints: [left_s9,",
                 "joints: expected the arm's joints [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]");
}

TEST(IdentifiedDynamicsFile, AnotherAssistSpringIsRefused) {
  expect_refused("offset_nm: 37.3", "offset_nm: 30",
                 "identified_with_s1_assist_spring: expected the arm's own s1_assist_spring (enabled, offset_nm 37.3");
}

TEST(IdentifiedDynamicsFile, ALinkBreakingTheTriangleInequalityIsRefused) {
  const sim::Inertial s0 = report().dynamics.links[0];  // a copy: report() returns a temporary
  std::ostringstream impossible;
  impossible << "inertia_com_kgm2: [" << 3.0 * s0.inertia_com_kgm2[1];
  std::ostringstream written;
  written.precision(8);
  written << "inertia_com_kgm2: [" << s0.inertia_com_kgm2[0];
  expect_refused(written.str(), impossible.str(),
                 "links[0].inertia_com_kgm2: expected a rigid body's inertia about the COM (ixx iyy izz ixy ixz iyz)");
}

TEST(IdentifiedDynamicsFile, ALinkOfAnotherJointIsRefused) {
  expect_refused("- joint: left_e0", "- joint: left_e9", "links[2].joint: expected 'left_e0'");
}

TEST(IdentifiedDynamicsFile, NegativeCoulombFrictionIsRefused) {
  expect_refused("coulomb_nm: [0.1,", "coulomb_nm: [-0.1,", "friction.coulomb_nm: expected a list of 7 numbers in [0,");
}

}  // namespace
}  // namespace purkinje::app
