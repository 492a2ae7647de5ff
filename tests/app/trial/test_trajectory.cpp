#include "trial/trajectory.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <numbers>
#include <string>

#include "config/task_config.hpp"
#include "purkinje/types/error.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

using testing::TempDir;

const std::string kTrajectories = std::string(PURKINJE_SOURCE_DIR) + "/config/trajectories/";

std::string load_error(const std::string& path, std::size_t min_samples = 1) {
  try {
    load_joint_samples(path, kArmDof, min_samples);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Trajectory, WrongColumnCountNamesFileAndLine) {
  TempDir dir;
  const std::string path = dir.write("t.txt", "1 2 3 4 5 6 7\n1 2 3 4 5 6\n");
  EXPECT_EQ(load_error(path), path + ":2: expected 7 columns (one per joint of the task's arm), got 6");
}

// A six-joint arm's task: six columns a line; Baxter's seven are refused, naming file, line and count.
TEST(Trajectory, ReadsAsManyColumnsAsTheArmHasJoints) {
  TempDir dir;
  const std::string six = dir.write("six.txt", "0.1 0.2 0.3 0.4 0.5 0.6\n0.1 0.2 0.3 0.4 0.5 0.7\n");
  const Trajectory t = make_trajectory(six, "", 0.002, 2, 1, 6);
  EXPECT_EQ(t.dof, 6u);
  EXPECT_EQ(t.samples[1].dof, 6u);
  EXPECT_DOUBLE_EQ(t.samples[1].position_rad[5], 0.7);
  EXPECT_NEAR(t.samples[0].velocity_rad_s[5], 0.1 / 0.002, 1e-9);  // one-sided: (0.7 - 0.6) / 2 ms
  const std::string seven = dir.write("seven.txt", "1 2 3 4 5 6 7\n");
  try {
    make_trajectory(seven, "", 0.002, 1, 1, 6);
    FAIL() << "read 7 columns for a 6-joint arm";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), seven + ":1: expected 6 columns (one per joint of the task's arm), got 7");
  }
}

TEST(Trajectory, NonNumberNamesLineAndColumn) {
  TempDir dir;
  const std::string path = dir.write("t.txt", "1 2 3 4 5 6 7\n\n1 2 x3 4 5 6 7\n");
  EXPECT_EQ(load_error(path), path + ":3: column 3: expected a number, got 'x3'");
}

TEST(Trajectory, NanAndInfinityAreRejected) {
  TempDir dir;
  const std::string nan = dir.write("nan.txt", "1 2 3 4 nan 6 7\n");
  EXPECT_EQ(load_error(nan), nan + ":1: column 5: expected a finite number, got 'nan'");
  const std::string inf = dir.write("inf.txt", "1 2 3 4 5 6 -inf\n");
  EXPECT_EQ(load_error(inf), inf + ":1: column 7: expected a finite number, got '-inf'");
}

TEST(Trajectory, TooFewSamplesNamesTheCounts) {
  TempDir dir;
  const std::string path = dir.write("short.txt", "1 2 3 4 5 6 7\n1 2 3 4 5 6 7\n");
  EXPECT_EQ(load_error(path, 1000), path + ": expected at least 1000 samples (lines), got 2");
}

TEST(Trajectory, MissingFileIsNamed) {
  EXPECT_NE(load_error("/nonexistent/traj.txt").find("/nonexistent/traj.txt: cannot open"), std::string::npos);
}

// Opening a FIFO for reading waits for a writer: the run hung before any error. /dev/zero
// (a device, no line breaks) grew one line until memory ran out.
TEST(Trajectory, AFifoOrADeviceIsRefusedWithoutOpeningIt) {
  TempDir dir;
  const std::string fifo = (dir.path() / "fifo.txt").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(load_error(fifo), fifo + ": expected a regular text file of samples, got a FIFO (named pipe)");
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero: expected a regular text file of samples, got a device");
}

// The reader holds the task's samples and one bounded line: rows past them are never read
// (the bad last line here would be refused if it were), and a line past 4096 bytes is refused.
TEST(Trajectory, ReadingStopsAtTheTasksSamplesAndALineIsBounded) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 3; ++i) text += "1 2 3 4 5 6 7\n";
  const std::string path = dir.write("t.txt", text + "not a sample\n");
  EXPECT_EQ(load_joint_samples(path, kArmDof, 3, nullptr, 3).size(), 3u);
  const std::string long_line = dir.write("long.txt", "1 2 3 4 5 6 7" + std::string(5000, ' ') + "\n");
  EXPECT_EQ(load_error(long_line), long_line + ":1: a line of 5013 bytes, expected at most 4096 (one sample: 7 numbers)");
}

TEST(Trajectory, FiniteDifferencesOfASineMatchItsDerivative) {
  // Central differences on sin(w t): gain sin(w T)/(w T), no phase error.
  const double period_s = 0.002, w = 2.0 * std::numbers::pi / 2.0;  // one cycle per 2 s trial
  std::vector<JointVector> x(1000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k][0] = std::sin(w * static_cast<double>(k) * period_s);
  const auto d = differentiate(x, 1000, period_s, 1);
  const double gain = std::sin(w * period_s) / (w * period_s);
  for (std::size_t k = 1; k + 1 < x.size(); ++k)
    EXPECT_NEAR(d[k][0], gain * w * std::cos(w * static_cast<double>(k) * period_s), 1e-12);
}

TEST(Trajectory, SegmentBoundariesAreNotDifferentiatedAcross) {
  std::vector<JointVector> x(4);
  x[0][0] = 0.0, x[1][0] = 1.0, x[2][0] = 10.0, x[3][0] = 11.0;  // two segments of 2, a jump between
  const auto d = differentiate(x, 2, 1.0, 1);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(d[k][0], 1.0) << k;
}

TEST(Trajectory, CircleLoadsWithVelocitiesAndEnvelope) {
  const Trajectory t = make_trajectory(kTrajectories + "horizontalCircle_1000samples_2seconds_r12_position.txt",
                                       kTrajectories + "horizontalCircle_1000samples_2seconds_r12_velocity.txt",
                                       0.002, 1000, 1, kArmDof);
  ASSERT_EQ(t.samples.size(), 1000u);
  EXPECT_EQ(t.segments(), 1u);
  EXPECT_DOUBLE_EQ(t.sample(0, 0).position_rad[0], -0.76252975);  // the file's first value
  const ReferenceEnvelope e = reference_envelope(t);
  // The circle's ranges of the reference sheet (cerebellar-network.md, MF table) contain these.
  EXPECT_GE(e.position_min_rad[0], -0.97);
  EXPECT_LE(e.position_max_rad[0], -0.55);
  EXPECT_GE(e.position_min_rad[3], 0.58);
  EXPECT_LE(e.position_max_rad[3], 1.80);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_LT(e.position_min_rad[j], e.position_max_rad[j]) << j;
}

TEST(Trajectory, VelocityFromPositionsAgreesWithThePublishedVelocity) {
  const std::string q = kTrajectories + "horizontalCircle_1000samples_2seconds_r12_position.txt";
  const Trajectory published =
      make_trajectory(q, kTrajectories + "horizontalCircle_1000samples_2seconds_r12_velocity.txt", 0.002, 1000, 1, kArmDof);
  const Trajectory derived = make_trajectory(q, "", 0.002, 1000, 1, kArmDof);
  // e1 swings over ~1.2 rad at up to ~1.8 rad/s; central differences at 2 ms agree to a few %.
  double max_published = 0.0, max_diff = 0.0;
  for (std::size_t k = 1; k + 1 < 1000; ++k) {
    max_published = std::max(max_published, std::abs(published.samples[k].velocity_rad_s[3]));
    max_diff = std::max(max_diff,
                        std::abs(published.samples[k].velocity_rad_s[3] - derived.samples[k].velocity_rad_s[3]));
  }
  EXPECT_GT(max_published, 1.0);
  EXPECT_LT(max_diff, 0.05 * max_published);
}

// Two samples 2 ms apart, e1 (column 4) moving by `step_rad`: a step of step_rad / 0.002 rad/s.
Trajectory two_samples(const TempDir& dir, double step_rad, std::size_t samples_per_segment = 2) {
  const std::string path = dir.write("step.txt", "0 0 0 0 0 0 0\n\n0 0 0 " + std::to_string(step_rad) + " 0 0 0\n");
  return make_trajectory(path, "", 0.002, samples_per_segment, 2 / samples_per_segment, kArmDof);
}

const std::vector<std::string> kBaxterLeft = {"left_s0", "left_s1", "left_e0", "left_e1",
                                              "left_w0", "left_w1", "left_w2"};
// baxter.urdf's <limit velocity>, rad/s.
const std::vector<double> kBaxterVelocity = {1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0};

std::string velocity_error(const Trajectory& t, const std::string& path) {
  try {
    check_velocity_limits(t, path, kBaxterLeft, kBaxterVelocity);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryVelocity, AJumpAboveTheLimitNamesFileLineJointAndLimit) {
  TempDir dir;
  // 0.01 rad in 2 ms = 5 rad/s > 1.5 x 1.5 rad/s; the sample sits on line 3 (line 2 is blank).
  const Trajectory t = two_samples(dir, 0.01);
  EXPECT_EQ(velocity_error(t, "step.txt"),
            "step.txt:3: left_e1 steps at 5 rad/s from the sample before, expected at most 2.25 rad/s "
            "(1.5 x the URDF's <limit velocity> 1.5 rad/s)");
}

TEST(TrajectoryVelocity, AStepWithinTheMarginIsKept) {
  TempDir dir;
  // 0.0036 rad in 2 ms = 1.8 rad/s: above the URDF's 1.5, below 2.25 (the paper's circle does 1.79 on e1).
  EXPECT_EQ(velocity_error(two_samples(dir, 0.0036), "step.txt"), "");
  // 0.0044 rad in 2 ms = 2.2 rad/s: still within; 0.0046 (2.3 rad/s) is not.
  EXPECT_EQ(velocity_error(two_samples(dir, 0.0044), "step.txt"), "");
  EXPECT_NE(velocity_error(two_samples(dir, 0.0046), "step.txt"), "");
}

TEST(TrajectoryVelocity, SegmentBoundariesAreNotSteps) {
  TempDir dir;
  // Two 1-sample segments: the jump between them is a new movement, which the approach ramps to.
  const std::string path = dir.write("step.txt", "0 0 0 0 0 0 0\n0 0 0 1 0 0 0\n");
  const Trajectory t = make_trajectory(path, "", 0.002, 1, 2, kArmDof);
  EXPECT_EQ(velocity_error(t, path), "");
}

// The paper's tasks, run on the real Baxter: e1 at 1.79 rad/s (1.19 x the URDF's 1.5) is kept,
// and every sample of theirs (and of the unseen Lissajous) is 0.64 rad or more inside the limits.
TEST(TrajectoryVelocity, ThePapersTasksPass) {
  for (const char* name : {"circle.yaml", "eight.yaml", "target_reaching.yaml", "unseen.yaml"}) {
    const TaskConfig task = load_task(std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/" + name);
    const Trajectory t = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s,
                                         task.samples_per_trial, task.segments, task.arm.joints.size());
    EXPECT_NO_THROW(check_joint_limits(t, task)) << name;
  }
}

// baxter.urdf's <limit lower/upper>, rad.
const std::vector<double> kBaxterLower = {-1.70167993878, -2.147, -3.05417993878, -0.05, -3.059, -1.57079632679, -3.059};
const std::vector<double> kBaxterUpper = {1.70167993878, 1.047, 3.05417993878, 2.618, 3.059, 2.094, 3.059};

// 1000 samples standing at e1 = 1.0 but the last, on line 1000, at `last_e1`.
Trajectory last_e1_at(const TempDir& dir, double last_e1) {
  std::string text;
  for (int k = 0; k < 999; ++k) text += "-0.7 -0.2 0 1.0 0 0.5 0\n";
  text += "-0.7 -0.2 0 " + std::to_string(last_e1) + " 0 0.5 0\n";
  return make_trajectory(dir.write("e1.txt", text), "", 0.002, 1000, 1, kArmDof);
}

std::string position_error(const Trajectory& t) {
  try {
    check_position_limits(t, "e1.txt", kBaxterLeft, kBaxterLower, kBaxterUpper);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// e1's lower limit is -0.05 rad: with the 0.1 rad margin a sample must be at least 0.05 rad.
// Every sample is checked, the last as the first.
TEST(TrajectoryPosition, ASampleInsideTheMarginOfALimitNamesFileLineJointValueAndLimit) {
  TempDir dir;
  EXPECT_EQ(position_error(last_e1_at(dir, 0.04)),
            "e1.txt:1000: left_e1 = 0.04 rad, expected at least 0.05 rad (the URDF's <limit lower> -0.05 rad "
            "plus a 0.1 rad margin)");
  EXPECT_EQ(position_error(last_e1_at(dir, -0.3)).rfind("e1.txt:1000: left_e1 = -0.3 rad, expected at least", 0), 0u);
}

TEST(TrajectoryPosition, ASampleOnTheMarginIsKept) {
  TempDir dir;
  EXPECT_EQ(position_error(last_e1_at(dir, 0.06)), "");
  EXPECT_EQ(position_error(last_e1_at(dir, 2.5)), "");  // upper 2.618 - 0.1 = 2.518
  EXPECT_NE(position_error(last_e1_at(dir, 2.53)), "");
}

}  // namespace
}  // namespace purkinje::app
