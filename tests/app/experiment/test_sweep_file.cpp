// The sweep file and its plan, in process: each bad file is refused with the sweep file's
// line and the key before anything runs; the points are the product (or the zip) of the
// values, a stage per point and seed, each with the task file `purkinje run` will read.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "config/task_config.hpp"
#include "experiment/sweep_file.hpp"
#include "experiment/sweep_plan.hpp"
#include "purkinje/types/error.hpp"
#include "trial/in_process_arm.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kCircle = std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/circle.yaml";

std::string sweep_text(const std::string& body) {
  return "task: " + kCircle + "\ncontroller: position\ntrials: 4\nseeds: [1, 2]\n" + body;
}

// The message of the ConfigError load_sweep + make_sweep_plan throw; empty when none.
std::string refusal(const TempDir& dir, const std::string& text) {
  const std::string file = dir.write("sweep.yaml", text);
  try {
    make_sweep_plan(load_sweep(file), (dir.path() / "out").string());
  } catch (const ConfigError& e) {
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << "a refused sweep creates nothing";
    return e.what();
  }
  return "";
}

void expect_refusal(const std::string& body, const std::string& pattern) {
  TempDir dir;
  const std::string what = refusal(dir, sweep_text(body));
  EXPECT_TRUE(std::regex_search(what, std::regex(pattern))) << "got: " << what << "\nwanted: " << pattern;
}

TEST(SweepFile, UnknownTopLevelKeyNamesFileLineAndKey) {
  expect_refusal("trails: 3\n", R"(sweep\.yaml:5:1: trails: unknown key)");
}

TEST(SweepFile, UnknownTaskKeyNamesTheParameterLineAndKey) {
  expect_refusal("parameters:\n  - {key: trial.count_max, values: [1, 2]}\n",
                 R"(sweep\.yaml:6:5: parameters: trial\.count_max: a value the task refuses: .*trial: unknown key)");
}

TEST(SweepFile, ValueOfTheWrongTypeNamesTheParameter) {
  expect_refusal("parameters:\n  - {key: trials.order, values: [sequential, 5]}\n",
                 R"(sweep\.yaml:6:5: parameters: trials\.order: a value the task refuses: .*expected one of sequential, random_segment, got '5')");
}

TEST(SweepFile, ArmKeyOfTheWrongTypeIsRefused) {
  expect_refusal("parameters:\n  - {key: arm.integrator_accuracy, values: [fine]}\n",
                 R"(sweep\.yaml:6:5: parameters: arm\.integrator_accuracy: a value the task refuses: .*integrator_accuracy)");
}

TEST(SweepFile, EmptyValueListIsAnEmptyProduct) {
  expect_refusal("parameters:\n  - {key: metrics.aligned_delay_s, values: []}\n",
                 R"(sweep\.yaml:6:\d+: parameters\[0\]\.values: expected a non-empty list)");
}

TEST(SweepFile, RangeOfNoValuesIsAnEmptyProduct) {
  expect_refusal("parameters:\n  - key: metrics.aligned_delay_s\n    range: {from: 0.02, to: 0.1, count: 0}\n",
                 R"(sweep\.yaml:7:\d+: parameters\[0\]\.range\.count: expected an integer in \[1, )");
}

TEST(SweepFile, ZippedListsOfDifferentLengthsAreRefused) {
  expect_refusal("combine: zip\nparameters:\n  - {key: metrics.aligned_delay_s, values: [0.02, 0.05]}\n"
                 "  - {key: trials.order, values: [sequential]}\n",
                 R"(sweep\.yaml:8:5: parameters: trials\.order: expected 2 values like parameters\[0\])");
}

TEST(SweepFile, SeedsAndTrialsOfTheirOwnAreNotParameters) {
  expect_refusal("parameters:\n  - {key: seed, values: [1, 2]}\n", R"(sweep\.yaml:6:\d+: parameters\[0\]\.key: expected a key path)");
}

TEST(SweepFile, RepeatedSeedIsRefused) {
  TempDir dir;
  const std::string what = refusal(dir, "task: " + kCircle + "\ntrials: 4\nseeds: [1, 1]\n");
  EXPECT_NE(what.find("sweep.yaml:3:"), std::string::npos) << what;
  EXPECT_NE(what.find("distinct"), std::string::npos) << what;
}

TEST(SweepFile, MissingTaskIsNamed) {
  TempDir dir;
  const std::string what = refusal(dir, "task: nowhere.yaml\ntrials: 4\n");
  EXPECT_TRUE(std::regex_search(what, std::regex(R"(sweep\.yaml:1:\d+: task: expected an existing task file)"))) << what;
}

// 2 x 3 crossed values and 2 seeds: 6 points, the first parameter slowest, 12 stages.
TEST(SweepPlan, CrossedValuesGiveEveryCombinationInFileOrder) {
  TempDir dir;
  const std::string file = dir.write(
      "sweep.yaml", sweep_text("parameters:\n  - {key: trials.order, values: [sequential, random_segment]}\n"
                               "  - key: metrics.aligned_delay_s\n    range: {from: 0.02, to: 0.1, count: 3}\n"));
  const SweepPlan sp = make_sweep_plan(load_sweep(file), (dir.path() / "out").string());
  ASSERT_EQ(sp.points.size(), 6u);
  ASSERT_EQ(sp.plan.stages.size(), 12u);
  EXPECT_EQ(sp.points[1].value_of, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(sp.points[3].value_of, (std::vector<std::size_t>{1, 0}));
  // The range's ends exactly, and its middle: (0.02 + 0.1) / 2.
  EXPECT_EQ(sp.sweep.parameters[1].labels, (std::vector<std::string>{"0.02", "0.06", "0.1"}));
  EXPECT_EQ(sp.plan.stages[sp.stage_of(4, 1)].name, "point-4-seed-2");
  // The stage's task file as `purkinje run` reads it: its point's values, seed, trials, controller.
  const Stage& s = sp.plan.stages[sp.stage_of(4, 1)];
  const std::string task = dir.write("check/task.yaml", s.task_yaml);
  const TaskConfig t = load_task(task);
  EXPECT_EQ(t.order, TrialOrder::kRandomSegment);
  EXPECT_DOUBLE_EQ(t.aligned_delay_s, 0.06);
  EXPECT_EQ(t.seed, 2u);
  EXPECT_EQ(t.trials, 4u);
  EXPECT_EQ(t.controller, "position");
}

// The paper's network holds its 36 M PF-PC weights as 4-byte floats: configuring it at the
// check makes at least 144 MB resident, the floor of what a stage's sbatch --mem must hold.
TEST(SweepPlan, StageMemoryIsMeasuredByConfiguringTheController) {
  if (!have_simulator()) GTEST_SKIP() << "the check configures a controller on the simulated arm";
  TempDir dir;
  const std::string file = dir.write("sweep.yaml", "task: " + kCircle + "\ncontroller: cerebellar\ntrials: 2\n"
                                                   "parameters:\n  - {key: trials.order, values: [sequential]}\n");
  const SweepPlan sp = make_sweep_plan(load_sweep(file), (dir.path() / "out").string());
  EXPECT_GE(sp.stage_memory_bytes, 36'000'000ull * sizeof(float));
  std::printf("a cerebellar stage's memory need, measured at the check: %.0f MiB\n",
              static_cast<double>(sp.stage_memory_bytes) / (1 << 20));
}

TEST(SweepPlan, ZippedValuesPairInOrder) {
  TempDir dir;
  const std::string file = dir.write(
      "sweep.yaml", sweep_text("combine: zip\nparameters:\n  - {key: trials.order, values: [sequential, random_segment]}\n"
                               "  - {key: metrics.aligned_delay_s, values: [0.02, 0.1]}\n"));
  const SweepPlan sp = make_sweep_plan(load_sweep(file), (dir.path() / "out").string());
  ASSERT_EQ(sp.points.size(), 2u);
  EXPECT_EQ(sp.points[1].value_of, (std::vector<std::size_t>{1, 1}));
}

// arm.sea.stiffness_scale: every spring of the arm file times the factor, in the stage's own arm file.
TEST(SweepPlan, StiffnessScaleWritesTheStagesArmFile) {
  TempDir dir;
  const std::string file = dir.write("sweep.yaml", "task: " + kCircle + "\ntrials: 2\nparameters:\n"
                                                   "  - {key: arm.sea.stiffness_scale, values: [0.5]}\n");
  const SweepPlan sp = make_sweep_plan(load_sweep(file), (dir.path() / "out").string());
  ASSERT_EQ(sp.plan.stages.size(), 1u);
  const Stage& s = sp.plan.stages[0];
  fs::create_directories(dir.path() / "out" / s.name);
  ASSERT_EQ(s.files.size(), 1u);
  ASSERT_EQ(s.files[0].first, "arm.yaml");
  dir.write("out/" + s.name + "/arm.yaml", s.files[0].second);
  const TaskConfig t = load_task(dir.write("out/" + s.name + "/task.yaml", s.task_yaml));
  // baxter_left.yaml: 843 N m/rad at the shoulder, 250 at the wrist.
  EXPECT_DOUBLE_EQ(t.arm.sea[0].stiffness_nm_per_rad, 421.5);
  EXPECT_DOUBLE_EQ(t.arm.sea[6].stiffness_nm_per_rad, 125.0);
  EXPECT_EQ(t.seed, 1234u) << "no seeds: the task's own";
}

}  // namespace
}  // namespace purkinje::app
