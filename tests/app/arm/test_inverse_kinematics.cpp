// The arm room's kinematics: the hand's pose against the rigid-body model's, the Jacobian against
// finite differences, inverse kinematics against closed forms (a planar 2-link arm; a planar
// 3-link arm with the hand's angle held, and without it, its one spare freedom), and the paper's
// circle for Baxter against the authors' joint-space file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "arm/arm_init.hpp"
#include "arm/chain_kinematics.hpp"
#include "arm/inverse_kinematics.hpp"
#include "arm/trajectory_command.hpp"
#include "baxter_arm.hpp"
#include "config/arm_config_file.hpp"
#include "csv_column.hpp"
#include "planar_urdf.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_options.hpp"
#include "run/run_task.hpp"
#include "temp_dir.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {
namespace {

using testing::csv_column;
using testing::planar_arm_urdf;
using testing::trials_column;
using testing::TempDir;

const std::string kSource = PURKINJE_SOURCE_DIR;
const std::string kCirclePath = kSource + "/config/trajectories/horizontalCircle_1000samples_2seconds_r12_";

std::vector<std::vector<double>> rows_of(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::vector<double> row;
    for (double x; s >> x;) row.push_back(x);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

sim::Chain baxter_chain() {
  const sim::ArmConfig arm = load_arm_config(kSource + "/config/arm/baxter_left.yaml");
  return sim::load_urdf_chain(arm.urdf_path, arm.base_link, arm.joints);
}

TEST(ChainKinematics, TheHandPointIsTheRigidBodyModels) {
  const sim::Chain chain = baxter_chain();
  const ChainKinematics k(chain);
  const sim::ArmModel model(chain, {false});
  for (const std::vector<double>& q : {std::vector<double>(7, 0.0), rows_of(kCirclePath + "position.txt")[0],
                                       std::vector<double>{0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7}}) {
    JointVector packed{};
    for (std::size_t j = 0; j < 7; ++j) packed[j] = q[j];
    const std::array<double, 3> want = model.end_effector_position_m(packed);
    const HandPose got = k.pose(q);

    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got.position_m[i], want[i], 1e-9);
  }
}

// d(pose)/dq_i by central differences (step 1e-6 rad: truncation ~1e-12, rounding ~1e-10).
TEST(ChainKinematics, TheJacobianIsTheDerivativeOfThePose) {
  const ChainKinematics k(baxter_chain());
  const std::vector<double> q = {0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7};
  Jacobian jac;
  const HandPose at = k.pose_and_jacobian(q, jac);
  for (std::size_t i = 0; i < 7; ++i) {
    std::vector<double> up = q, down = q;
    up[i] += 1e-6;
    down[i] -= 1e-6;
    const HandPose a = k.pose(up), b = k.pose(down);
    const Vec3 turn = rotation_error(a.rotation, b.rotation);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR((a.position_m[r] - b.position_m[r]) / 2e-6, jac[r][i], 1e-6) << i;
      EXPECT_NEAR(turn[r] / 2e-6, jac[3 + r][i], 1e-6) << i;
    }
  }
  (void)at;
}

IkOptions position_only() {
  IkOptions o;
  o.hold_orientation = false;
  o.rest_pull = 0.0;
  return o;
}

// The 2-link closed form: q2 = +-acos((x^2 + y^2 - L1^2 - L2^2) / (2 L1 L2)),
// q1 = atan2(y, x) - atan2(L2 sin q2, L1 + L2 cos q2); the seed picks the branch.
TEST(InverseKinematics, TwoLinkArmMeetsItsClosedFormOnTheSeedsBranch) {
  TempDir dir;
  const double l1 = 0.4, l2 = 0.3;
  const ChainKinematics k(sim::load_urdf_chain(dir.write("a.urdf", planar_arm_urdf({l1, l2})), "base", {"j1", "j2"}));
  const InverseKinematics ik(k, {0.0, 0.0}, position_only());
  const double x = 0.35, y = 0.3;
  for (double branch : {1.0, -1.0}) {
    const double q2 = branch * std::acos((x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2));
    const double q1 = std::atan2(y, x) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
    IkTarget t;
    t.position_m = {x, y, 0.0};
    const IkResult r = ik.solve(t, {0.2, branch * 1.0});
    EXPECT_LT(r.position_error_m, 1e-6);
    EXPECT_NEAR(r.q_rad[0], q1, 1e-5) << branch;
    EXPECT_NEAR(r.q_rad[1], q2, 1e-5) << branch;
  }
}

// A 3-link arm with the hand's angle phi held is determined: the wrist is at p - L3 (cos phi,
// sin phi), then the 2-link form, and q3 = phi - q1 - q2.
TEST(InverseKinematics, ThreeLinkArmWithItsHandAngleHeldMeetsTheClosedForm) {
  TempDir dir;
  const double l1 = 0.4, l2 = 0.3, l3 = 0.1, phi = 0.5;
  const ChainKinematics k(
      sim::load_urdf_chain(dir.write("a.urdf", planar_arm_urdf({l1, l2, l3})), "base", {"j1", "j2", "j3"}));
  IkOptions o = position_only();
  o.hold_orientation = true;
  const InverseKinematics ik(k, {0, 0, 0}, o);
  const double x = 0.45, y = 0.35, wx = x - l3 * std::cos(phi), wy = y - l3 * std::sin(phi);
  const double q2 = std::acos((wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2 * l1 * l2));
  const double q1 = std::atan2(wy, wx) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  IkTarget t;
  t.position_m = {x, y, 0.0};
  t.rotation = {{{std::cos(phi), -std::sin(phi), 0}, {std::sin(phi), std::cos(phi), 0}, {0, 0, 1}}};
  const IkResult r = ik.solve(t, {0.1, 0.8, 0.1});
  EXPECT_LT(r.position_error_m, 1e-6);
  EXPECT_LT(r.orientation_error_rad, 1e-6);
  EXPECT_NEAR(r.q_rad[0], q1, 1e-5);
  EXPECT_NEAR(r.q_rad[1], q2, 1e-5);
  EXPECT_NEAR(r.q_rad[2], phi - q1 - q2, 1e-5);
}

// Without the angle, the 3-link arm has one spare freedom: the hand angle phi. Solved again and
// again at one point, the null-space pull settles on the phi whose closed-form pose is nearest the
// rest pose (found here by scanning phi on the same branch), the point still met.
TEST(InverseKinematics, ThreeLinkArmsSpareFreedomSettlesNearestTheRestPose) {
  TempDir dir;
  const double l1 = 0.4, l2 = 0.3, l3 = 0.2, x = 0.5, y = 0.3;
  const ChainKinematics k(
      sim::load_urdf_chain(dir.write("a.urdf", planar_arm_urdf({l1, l2, l3})), "base", {"j1", "j2", "j3"}));
  const std::vector<double> rest = {0.2, 0.9, 0.6};
  IkOptions o = position_only();
  o.rest_pull = 0.2;
  const InverseKinematics ik(k, rest, o);
  IkTarget t;
  t.position_m = {x, y, 0.0};
  IkResult r = ik.solve(t, rest);
  for (int i = 0; i < 400; ++i) r = ik.solve(t, r.q_rad);
  EXPECT_LT(r.position_error_m, 1e-6);
  double best = 1e300;
  std::vector<double> nearest;
  for (double phi = -std::numbers::pi; phi < std::numbers::pi; phi += 1e-5) {
    const double wx = x - l3 * std::cos(phi), wy = y - l3 * std::sin(phi);
    const double c2 = (wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (std::abs(c2) > 1.0) continue;
    const double q2 = std::acos(c2);  // the elbow's branch of the rest pose (q2 > 0)
    const double q1 = std::atan2(wy, wx) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
    const std::vector<double> q = {q1, q2, phi - q1 - q2};
    double d = 0.0;
    for (int j = 0; j < 3; ++j) d += (q[j] - rest[j]) * (q[j] - rest[j]);
    if (d < best) best = d, nearest = q;
  }
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.q_rad[j], nearest[j], 1e-3) << j;
}

TrajectoryOptions baxter_circle(const TempDir& dir) {
  TrajectoryOptions o;
  o.shape = "circle";
  o.arm_path = kSource + "/config/arm/baxter_left.yaml";
  o.start_rad = rows_of(kCirclePath + "position.txt")[0];  // the authors' first sample: their branch
  o.out_dir = (dir.path() / "tasks").string();
  return o;
}

// The default circle from the authors' first sample against their joint-space file: within
// 0.05 rad per joint at every sample (their hand points, in this model, lie 0.1187-0.1282 m from
// the centre: their tool point differs from the URDF's by millimetres, so the joints cannot agree
// exactly), the IK within 0.1 mm of the path.
double worst_against_authors(const TrajectoryOptions& o, const std::string& authors_file) {
  const JointPath p = plan_joint_path(o);
  const std::vector<std::vector<double>> authors = rows_of(authors_file);
  EXPECT_EQ(p.position_rad.size(), authors.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(authors.size(), p.position_rad.size()); ++k)
    for (std::size_t j = 0; j < 7; ++j) worst = std::max(worst, std::abs(p.position_rad[k][j] - authors[k][j]));
  EXPECT_LT(p.worst_position_error_m, kIkToleranceM);
  EXPECT_LT(p.worst_orientation_error_rad, 1e-3);
  return worst;
}

// The same for the eight, its centre and its first sample the authors'.
TEST(Trajectory, BaxtersDefaultEightIsTheAuthorsWithin50Milliradians) {
  TempDir dir;
  TrajectoryOptions o = baxter_circle(dir);
  const std::string eight = kSource + "/config/trajectories/eightTrajectory_1000samples_2seconds_r12_position.txt";
  o.shape = "eight";
  o.path.shape = PathShape::kEight;
  o.path.centre_m = kPaperEightCentreM;
  o.start_rad = rows_of(eight)[0];
  EXPECT_LT(worst_against_authors(o, eight), 0.05);
}

TEST(Trajectory, BaxtersDefaultCircleIsTheAuthorsWithin50Milliradians) {
  TempDir dir;
  EXPECT_LT(worst_against_authors(baxter_circle(dir), kCirclePath + "position.txt"), 0.05);
}

// Reaches: one segment per target, each from the centre (the same joint pose at each start) to
// its target at mid-segment (the minimum-jerk profile's s = 1) and back.
TEST(Trajectory, ReachesStartTogetherAndTouchEachTargetHalfway) {
  TempDir dir;
  TrajectoryOptions o = baxter_circle(dir);
  o.shape = "targets";
  o.path.shape = PathShape::kTargets;
  o.start_rad = rows_of(kCirclePath + "position.txt")[0];
  const Vec3 c = kPaperCentreM;
  const std::vector<Vec3> targets = {{c[0] + 0.1, c[1], c[2]}, {c[0], c[1] - 0.1, c[2] + 0.05}};
  o.targets_path = dir.write("targets.txt", "0.621385 -0.422713 -0.232946\n0.521385 -0.522713 -0.182946\n");
  const JointPath p = plan_joint_path(o);
  ASSERT_EQ(p.cartesian.segments, 2u);
  ASSERT_EQ(p.position_rad.size(), 2000u);
  const ChainKinematics k(baxter_chain());
  for (std::size_t s = 0; s < 2; ++s) {
    for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(p.position_rad[s * 1000][j], p.position_rad[0][j]);
    const HandPose at_target = k.pose(p.position_rad[s * 1000 + 500]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(at_target.position_m[i], targets[s][i], kIkToleranceM) << s;
  }
}

// From the URDF to a run: `arm init`, then the circle for that arm file (its task passes the
// run's reader and checks), then a trial of it under the position controller, tracked within
// twice the factory baseline's circle MAE.
TEST(Trajectory, FromTheUrdfToAPositionRun) {
  TempDir dir;
  const ArmInitOptions arm = testing::baxter_arm_options((dir.path() / "arm.yaml").string());
  ASSERT_EQ(arm_init(arm), 0);
  TrajectoryOptions o = baxter_circle(dir);
  o.arm_path = arm.out_path;
  ASSERT_EQ(trajectory_command(o), 0);
  const JointPath p = plan_joint_path(o);
  const std::vector<std::vector<double>> written = rows_of(o.out_dir + "/circle_position.txt");
  ASSERT_EQ(written.size(), p.position_rad.size());
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(written[500][j], p.position_rad[500][j], 1e-8);
  EXPECT_EQ(rows_of(o.out_dir + "/circle_velocity.txt").size(), 1000u);
  EXPECT_EQ(rows_of(o.out_dir + "/circle_xyz.txt").size(), 1000u);
  std::ifstream task(o.out_dir + "/circle.yaml");
  std::stringstream text;
  text << task.rdbuf();
  EXPECT_NE(text.str().find("samples_per_trial: 1000"), std::string::npos);
  RunOptions run;
  run.task_path = o.out_dir + "/circle.yaml";
  run.trials = 1;
  run.out_dir = (dir.path() / "run").string();
  run.telemetry = TelemetryMode::kNone;
  EXPECT_EQ(run_task(run), 0);
  const std::filesystem::path trials = run.out_dir + "/trials.csv";
  ASSERT_EQ(csv_column(trials, "task"), std::vector<std::string>{"circle"});
  ASSERT_EQ(csv_column(trials, "controller"), std::vector<std::string>{"position"});
  EXPECT_LT(trials_column(trials, "mae_rad").front(), 2 * 0.077);  // twice the factory baseline's circle MAE (Table III)
}

std::string refusal(const TrajectoryOptions& o) {
  try {
    plan_joint_path(o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

// Bad input (docs/bad-input.md): each check says which fails and where.
TEST(TrajectoryBadInput, APathOutOfReachNamesTheSample) {
  TempDir dir;
  TrajectoryOptions o = baxter_circle(dir);
  o.path.centre_m = {2.0, 0.0, 0.0};  // the arm reaches about 1.1 m
  const std::string what = refusal(o);
  EXPECT_EQ(what.substr(0, 45), "inverse kinematics: sample 0: the hand stays ") << what;
  EXPECT_NE(what.find(" mm from the path, expected below 0.1 mm"), std::string::npos) << what;
}

// The circle in 0.2 s: the hand at 3.8 m/s asks the joints for more than 1.5 x their 1.5 rad/s.
TEST(TrajectoryBadInput, ATooFastPathNamesTheSampleAndTheJoint) {
  TempDir dir;
  TrajectoryOptions o = baxter_circle(dir);
  o.path.period_s = 0.2;
  const std::string what = refusal(o);
  EXPECT_EQ(what.substr(0, 24), "velocity limit: sample 1") << what;
  EXPECT_NE(what.find(", joint left_"), std::string::npos) << what;
  EXPECT_NE(what.find("expected at most 2.25 (1.5 x the URDF's 1.5 rad/s"), std::string::npos) << what;
}

TEST(TrajectoryBadInput, AStartPoseOfTheWrongLengthIsNamed) {
  TempDir dir;
  TrajectoryOptions o = baxter_circle(dir);
  o.start_rad.pop_back();
  EXPECT_EQ(refusal(o), "--start: expected 7 joint positions (rad), got 6");
}

}  // namespace
}  // namespace purkinje::app
