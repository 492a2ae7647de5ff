// `purkinje arm init` (app/arm/arm_init): Baxter's left arm from its URDF against the shipped
// arm file (same joints, the rotor and damper by the rule the shipped ones were picked by, the
// gain rule's P on the shipped arm's own plants), the file through the strict loader and under a
// position run, a rigid arm, and each chain the command refuses, on tiny planar URDFs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "arm/actuator_rule.hpp"
#include "arm/arm_init.hpp"
#include "baxter_arm.hpp"
#include "config/arm_config_file.hpp"
#include "config/task_config.hpp"
#include "csv_column.hpp"
#include "experiment/compliance_plan.hpp"
#include "planar_urdf.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_options.hpp"
#include "run/run_task.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

using testing::baxter_arm_options;
using testing::csv_column;
using testing::lines_of;
using testing::planar_arm_urdf;
using testing::read_text;
using testing::trials_column;
using testing::kBaxterSprings;
using testing::kBaxterUrdf;
using testing::TempDir;

const std::string kSource = PURKINJE_SOURCE_DIR;
ArmInitOptions baxter_options(const TempDir& dir) { return baxter_arm_options((dir.path() / "arm.yaml").string()); }

// One draft of Baxter's left arm for the tests that read it (a draft takes seconds: the P search).
const ArmDraft& baxter_draft() {
  static const TempDir dir;
  static const ArmDraft draft = draft_arm(baxter_options(dir));
  return draft;
}

// The draft's file, written into `dir` (its URDF path relative to there).
std::string write_baxter_arm(const TempDir& dir) {
  ArmDraft d = baxter_draft();
  d.options.out_path = (dir.path() / "arm.yaml").string();
  return dir.write("arm.yaml", arm_yaml(d));
}

TEST(ArmInit, BaxtersLeftArmHasTheShippedJointsAndRotorsByTheRule) {
  const ArmDraft& d = baxter_draft();
  const sim::ArmConfig shipped = load_arm_config(kSource + "/config/arm/baxter_left.yaml");
  ASSERT_EQ(d.joints, shipped.joints);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const double k = d.sea[j].stiffness_nm_per_rad, rotor = d.sea[j].rotor_inertia_kgm2;
    EXPECT_EQ(k, shipped.sea[j].stiffness_nm_per_rad);
    // The mode sqrt(k / J_r) at 21 Hz (25 Hz, wrist) to the written 3 figures, as the shipped file says.
    EXPECT_NEAR(std::sqrt(k / rotor) / (2 * std::numbers::pi), j < 4 ? 21.0 : 25.0, 0.05) << d.joints[j];
    // The shipped 0.05 and 0.01 are those figures rounded to one: within 5 %.
    EXPECT_NEAR(rotor, shipped.sea[j].rotor_inertia_kgm2, 0.05 * shipped.sea[j].rotor_inertia_kgm2) << d.joints[j];
    EXPECT_NEAR(d.sea[j].damping_nms_per_rad / (2 * std::sqrt(k * rotor)), kSpringDampingRatio, 0.005);
    // The reference pose is the middle of the URDF's limits.
    EXPECT_DOUBLE_EQ(d.reference_pose_rad[j], 0.5 * (d.chain.joints[j].lower_rad + d.chain.joints[j].upper_rad));
  }
}

// On the plants the shipped gains were designed on (M over the circle's and the eight's poses):
// P is half the edge the rule accepts (2 P just past it is refused, just below accepted), and its
// slowest PD pole is within 15 % of the shipped gains' (past a few hundred N m/rad the pole
// hardly moves with P: the shipped P, picked on an earlier plant, sit on the same plateau).
TEST(ArmInit, PIsHalfTheRulesEdgeOnTheShippedArmsPlants) {
  const std::string tasks = kSource + "/config/tasks/";
  const std::vector<JointPlant> plants =
      rule_joint_plants(load_task(tasks + "circle.yaml"), load_task(tasks + "eight.yaml"));
  const sim::ArmConfig shipped = load_arm_config(kSource + "/config/arm/baxter_left.yaml");
  const std::vector<double> effort = {50, 50, 50, 50, 15, 15, 15};  // the URDF's <limit effort>
  for (std::size_t j = 0; j < plants.size(); ++j) {
    const RuleGains g = choose_position_gains(plants[j], effort[j], kArmInitLoopRateHz);
    const double shipped_pole = design_position_gains(plants[j], shipped.position_gains[j].p).slowest_pd_pole_per_s;
    EXPECT_NEAR(g.slowest_pd_pole_per_s, shipped_pole, 0.15 * shipped_pole) << plants[j].joint << " P " << g.gains.p;
    EXPECT_GE(g.min_damping_ratio, kRuleMinDampingRatio - 1e-9);
    if (j == 6) continue;  // w2 (M 0.00057 kg m^2): the loop-rate ceiling comes first
    EXPECT_NO_THROW(design_position_gains(plants[j], 2 * g.gains.p * 0.99)) << plants[j].joint;
    EXPECT_THROW(design_position_gains(plants[j], 2 * g.gains.p * 1.01), ConfigError) << plants[j].joint;
  }
}

// A rigid joint: the slowest pole sqrt(P / M) grows with P without bound, so P is the ceiling,
// min(effort / 0.01 rad, M (2 pi 1000 Hz / 20)^2), and D its critical damping 2 sqrt(P M) - c.
TEST(ArmInit, RigidJointGetsTheCeilingAndCriticalDamping) {
  JointPlant j;
  j.joint = "rigid";
  j.sea = {0.0, 0.0, 0.0};
  j.link_damping_nms_per_rad = 0.1;
  j.link_inertia_min_kgm2 = j.link_inertia_max_kgm2 = 0.02;
  const double pole_cap = 2 * std::numbers::pi * 1000.0 / 20.0;
  for (double effort : {1.0, 50.0}) {  // the effort bound (100 N m/rad) first, then the loop's (1974)
    const double ceiling = std::min(effort / 0.01, 0.02 * pole_cap * pole_cap);
    const RuleGains g = choose_position_gains(j, effort, 1000.0);
    EXPECT_NEAR(g.gains.p, ceiling, 1e-9 * ceiling) << effort;
    EXPECT_NEAR(g.gains.d, 2 * std::sqrt(ceiling * 0.02) - 0.1, 1e-4 * g.gains.d) << effort;
  }
}

TEST(ArmInit, TheWrittenFileLoadsThroughTheStrictLoaderAsDrafted) {
  TempDir dir;
  const ArmInitOptions o = baxter_options(dir);
  ASSERT_EQ(arm_init(o), 0);
  const ArmDraft& d = baxter_draft();
  const sim::ArmConfig loaded = load_arm_config(o.out_path);
  EXPECT_EQ(std::filesystem::path(loaded.urdf_path).lexically_normal(), std::filesystem::path(kBaxterUrdf).lexically_normal());
  EXPECT_EQ(loaded.base_link, "left_arm_mount");
  ASSERT_EQ(loaded.joints, d.joints);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    EXPECT_EQ(loaded.sea[j].rotor_inertia_kgm2, d.sea[j].rotor_inertia_kgm2);
    EXPECT_EQ(loaded.sea[j].damping_nms_per_rad, d.sea[j].damping_nms_per_rad);
    EXPECT_EQ(loaded.position_gains[j].p, d.gains[j].p);
    EXPECT_EQ(loaded.position_gains[j].i, 2.0 * d.gains[j].p);  // the rule's I = 2 P
    EXPECT_EQ(loaded.position_gains[j].d, d.gains[j].d);
  }
  EXPECT_FALSE(loaded.s1_assist.enabled);
}

// The generated arm under the position controller on the paper's circle, one trial: the run ends
// well and tracks as a position loop does (the factory baseline's circle MAE is 0.077 rad; the
// paper's Table III), with the bound at twice that.
TEST(ArmInit, APositionRunOnTheGeneratedArmTracksTheCircle) {
  TempDir dir;
  write_baxter_arm(dir);
  const std::string traj = kSource + "/config/trajectories/horizontalCircle_1000samples_2seconds_r12_";
  const std::string task = dir.write("task.yaml", "name: circle\narm: arm.yaml\ntrajectory:\n  position: " + traj +
                                                      "position.txt\n  velocity: " + traj +
                                                      "velocity.txt\n  sample_period_s: 0.002\n  samples_per_trial: 1000\n"
                                                      "trials: {count: 1, order: sequential}\ncontroller: position\n"
                                                      "controllers: {position: {}}\n");
  RunOptions o;
  o.task_path = task;
  o.out_dir = (dir.path() / "run").string();
  o.telemetry = TelemetryMode::kNone;
  ASSERT_EQ(run_task(o), 0);
  const std::filesystem::path trials = dir.path() / "run" / "trials.csv";
  ASSERT_EQ(lines_of(read_text(trials)).front().substr(0, 30), "trial,task,controller,mae_rad,");
  ASSERT_EQ(csv_column(trials, "controller"), std::vector<std::string>{"position"});
  const double mae = trials_column(trials, "mae_rad").front();
  EXPECT_GT(mae, 0.0);
  EXPECT_LT(mae, 2 * 0.077);
}

TEST(ArmInit, RigidArmHasNoRotorAndLoads) {
  TempDir dir;
  ArmInitOptions o = baxter_options(dir);
  o.stiffness_nm_per_rad.clear();
  o.rigid = true;
  ASSERT_EQ(arm_init(o), 0);
  const sim::ArmConfig loaded = load_arm_config(o.out_path);
  for (const sim::SeaParams& s : loaded.sea) {
    EXPECT_EQ(s.stiffness_nm_per_rad, 0.0);
    EXPECT_EQ(s.rotor_inertia_kgm2, 0.0);
  }
}

// --- Bad input (docs/bad-input.md): each names the URDF, the link or joint and the expected form.

std::string refusal(const std::string& xml, const std::string& base, const std::string& tip,
                    std::vector<double> springs = {}) {
  TempDir dir;
  ArmInitOptions o;
  o.urdf_path = dir.write("arm.urdf", xml);
  o.base_link = base;
  o.tip_link = tip;
  o.stiffness_nm_per_rad = std::move(springs);
  o.out_path = (dir.path() / "arm.yaml").string();
  try {
    draft_arm(o);
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(o.urdf_path + ": ", 0) == 0 || what.rfind("--sea", 0) == 0, true) << what;
    return what.rfind(o.urdf_path + ": ", 0) == 0 ? what.substr(o.urdf_path.size() + 2) : what;
  }
  ADD_FAILURE() << "accepted";
  return {};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const std::string kTwoLink = planar_arm_urdf({0.4, 0.3});

TEST(ArmInitBadInput, UnknownLinkIsNamed) {
  EXPECT_EQ(refusal(kTwoLink, "base", "palm"), "link 'palm' is not a <link> of the URDF");
}

TEST(ArmInitBadInput, TipNotBelowBaseIsNamed) {
  EXPECT_EQ(refusal(kTwoLink, "link2", "link1"),
            "tip link 'link1' is not below base link 'link2' (expected base as an ancestor of tip)");
}

TEST(ArmInitBadInput, BranchBetweenBaseAndTipIsNamed) {
  const std::string branch = replaced(kTwoLink, "  <link name=\"hand\"/>",
                                      "  <link name=\"hand\"/>\n  <link name=\"side\"><inertial><mass value=\"1\"/>"
                                      "<inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/>"
                                      "</inertial></link>\n  <joint name=\"side_j\" type=\"revolute\"><parent "
                                      "link=\"link1\"/><child link=\"side\"/><axis xyz=\"0 0 1\"/><limit effort=\"1\" "
                                      "lower=\"-1\" upper=\"1\" velocity=\"1\"/></joint>");
  EXPECT_EQ(refusal(branch, "base", "hand"),
            "link 'link1': a branch between base and tip (moving joints 'j2' and 'side_j'), expected one serial chain");
}

TEST(ArmInitBadInput, ContinuousJointIsNamed) {
  EXPECT_EQ(refusal(replaced(kTwoLink, "name=\"j2\" type=\"revolute\"", "name=\"j2\" type=\"continuous\""), "base", "hand"),
            "joint 'j2': type \"continuous\" cannot be bounded, expected \"revolute\" with <limit lower upper>");
}

TEST(ArmInitBadInput, MissingInertialIsNamed) {
  const std::string xml = replaced(kTwoLink, "<link name=\"link2\"><inertial>", "<link name=\"link2\"><dropped>");
  EXPECT_EQ(refusal(replaced(xml, "</inertial></link>\n  <link name=\"hand\"/>", "</dropped></link>\n  <link name=\"hand\"/>"),
                    "base", "hand"),
            "link 'link2': no <inertial><mass>; a moving link needs mass > 0 kg");
}

TEST(ArmInitBadInput, ZeroMassIsNamed) {
  const std::string xml = planar_arm_urdf({0.4, 0.3}, 2.8, 0.0);
  EXPECT_EQ(refusal(xml, "base", "hand").substr(0, 52), "link 'link1': <inertial><mass value> must be > 0 kg,");
}

TEST(ArmInitBadInput, ZeroEffortLimitIsNamed) {
  EXPECT_EQ(refusal(replaced(kTwoLink, "<limit effort=\"20\"", "<limit effort=\"0\""), "base", "hand"),
            "joint 'j1': <limit effort> must be > 0 N m");
}

TEST(ArmInitBadInput, ZeroVelocityLimitIsNamed) {
  const std::string xml = replaced(kTwoLink, "upper=\"2.8\" velocity=\"3\"/></joint>\n  <joint name=\"hand_fixed\"",
                                   "upper=\"2.8\" velocity=\"0\"/></joint>\n  <joint name=\"hand_fixed\"");
  EXPECT_EQ(refusal(xml, "base", "hand"),
            "joint 'j2': <limit velocity> must be > 0 rad/s (trajectories are checked against it), got 0");
}

TEST(ArmInitBadInput, SpringListOfTheWrongLengthIsNamed) {
  EXPECT_EQ(refusal(kTwoLink, "base", "hand", {100, 100, 100}),
            "--sea: expected 1 stiffness (for all joints) or 2 (one per joint, base to tip), got 3");
}

}  // namespace
}  // namespace purkinje::app
