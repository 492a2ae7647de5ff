#include "config/task_config.hpp"
#include "config/arm_config_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/types/error.hpp"
#include "temp_dir.hpp"
#include "trial/trial_order.hpp"

namespace purkinje::app {
namespace {

using testing::read_text;
using testing::TempDir;

const std::string kTasks = std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/";

// circle.yaml with absolute paths (so a copy in a temp dir still finds its files) and a
// line replaced: a user's one-line mistake.
// The shipped circle's cerebellar parameters, as config/tasks/circle.yaml states them.
const std::string kCircleCerebellar =
    "  cerebellar:\n    pipeline: auto\n    learned_joints: \"left_s0 left_s1 left_e0 left_e1 left_w0 left_w1\"\n"
    "    dcn_torque_nm_per_spike: [0.75, 1.0, 0.375, 0.5, 0.05, 0.05]\n    error_kp: [1.5, 2.0, 3.0, 2.0, 3.0, 3.0]\n"
    "    error_kv: [1.5, 1.0, 3.0, 1.0, 3.0, 0.5]\n    brake_kp: [20, 20, 20, 20, 3, 3]\n    brake_kd: [5, 5, 5, 5, 1, 1]";

std::string circle_with(const TempDir& dir, const std::string& from, const std::string& to) {
  std::string text = read_text(kTasks + "circle.yaml");
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  };
  for (std::size_t at = text.find(" ../"); at != std::string::npos; at = text.find(" ../", at + 1))
    text.replace(at + 1, 3, kTasks + "../");
  replace(from, to);
  return dir.write("task.yaml", text);
}

// 1-based line of the first occurrence of `needle` in the file.
int line_of(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return -1;
}

std::string load_error(const std::string& path) {
  try {
    load_task(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskConfig, CircleReadsThePapersSetUp) {
  const TaskConfig task = load_task(kTasks + "circle.yaml");
  EXPECT_EQ(task.name, "circle");
  EXPECT_EQ(task.sample_period_s, 0.002);
  EXPECT_EQ(task.samples_per_trial, 1000u);
  EXPECT_EQ(task.order, TrialOrder::kSequential);
  EXPECT_EQ(task.seed, 1234u);
  EXPECT_EQ(task.aligned_delay_s, 0.05);
  EXPECT_EQ(task.controller, "cerebellar");
  EXPECT_EQ(task.arm.joints.size(), 7u);
  EXPECT_EQ(task.arm.sea.size(), 7u);
  EXPECT_EQ(task.arm.sea[0].stiffness_nm_per_rad, 843.0);
  EXPECT_EQ(task.arm.sea[6].stiffness_nm_per_rad, 250.0);
  // The shipped arm file carries the sim's stable gains (the Gazebo ones are unstable on springs).
  EXPECT_EQ(task.arm.position_gains[1].p, purkinje::sim::default_position_gains("left_s1").p);
  EXPECT_EQ(task.arm.position_gains[4].d, purkinje::sim::default_position_gains("left_w0").d);
  EXPECT_FALSE(task.arm.gravity_compensation_in_torque_mode);
  EXPECT_TRUE(task.arm.s1_assist.enabled);
  EXPECT_EQ(task.arm.control_period_s, 0.002);
  EXPECT_EQ(task.arm.integrator, "ros2");
  EXPECT_EQ(task.arm.integrator_max_step_s, 2e-3);
}

TEST(TaskConfig, SwitchingDefaultsAreHoldAndLibfrankasTorqueRate) {
  const TaskConfig task = load_task(kTasks + "circle.yaml");
  EXPECT_EQ(task.fallback, "hold");
  EXPECT_TRUE(task.switches.empty());
  EXPECT_EQ(task.max_torque_rate_nm_s, 1000.0);  // libfranka's kMaxTorqueRate
  EXPECT_EQ(task.overrun_fault_ticks, 10u);
  EXPECT_EQ(task.switch_at(0), nullptr);
}

TEST(TaskConfig, SwitchesFallbackAndLoopSettingsAreRead) {
  TempDir dir;
  const std::string path = circle_with(dir, "controller: cerebellar\n",
                                       "controller: cerebellar\nfallback: position\n"
                                       "switches:\n  - {trial: 20, controller: position}\n"
                                       "  - {trial: 30, controller: cerebellar}\n"
                                       "loop: {max_torque_rate_nm_s: 0, overrun_fault_ticks: 0}\n");
  const TaskConfig task = load_task(path);
  EXPECT_EQ(task.fallback, "position");
  ASSERT_EQ(task.switches.size(), 2u);
  EXPECT_EQ(task.switch_at(20)->controller, "position");
  EXPECT_EQ(task.switch_at(30)->controller, "cerebellar");
  EXPECT_EQ(task.switch_at(25), nullptr);
  EXPECT_EQ(task.switches[1].origin, path + ":" + std::to_string(line_of(path, "trial: 30")) + ":5");
  EXPECT_EQ(task.max_torque_rate_nm_s, 0.0);
  EXPECT_EQ(task.overrun_fault_ticks, 0u);
}

TEST(TaskConfig, FallbackNoneMeansNoFallback) {
  TempDir dir;
  const std::string path = circle_with(dir, "controller: cerebellar\n", "controller: cerebellar\nfallback: none\n");
  EXPECT_TRUE(load_task(path).fallback.empty());
}

TEST(TaskConfig, SwitchesOutOfOrderAreAnErrorNamingTheEntry) {
  TempDir dir;
  const std::string path = circle_with(dir, "controller: cerebellar\n",
                                       "controller: cerebellar\nswitches:\n  - {trial: 30, controller: position}\n"
                                       "  - {trial: 20, controller: cerebellar}\n");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":" + std::to_string(line_of(path, "trial: 20")) + ":5: switches[1].trial: expected"),
            std::string::npos)
      << msg;
}

TEST(TaskConfig, NegativeTorqueRateIsAnErrorWithTheRange) {
  TempDir dir;
  const std::string path =
      circle_with(dir, "controller: cerebellar\n", "controller: cerebellar\nloop: {max_torque_rate_nm_s: -1}\n");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find("loop.max_torque_rate_nm_s: expected a number in [0, 1e+06], got '-1'"), std::string::npos) << msg;
}

TEST(TaskConfig, TargetReachingDrawsItsEightSegmentsFromTheSeed) {
  const TaskConfig task = load_task(kTasks + "target_reaching.yaml");
  EXPECT_EQ(task.order, TrialOrder::kRandomSegment);
  EXPECT_EQ(task.segments, 8u);
  const auto a = trial_segments(task.order, task.segments, 800, task.seed);
  EXPECT_EQ(a, trial_segments(task.order, task.segments, 800, task.seed));
  EXPECT_NE(a, trial_segments(task.order, task.segments, 800, task.seed + 1));
  std::array<int, 8> count{};
  for (std::uint32_t s : a) ++count.at(s);
  // 800 uniform draws over 8: each segment 100 +- 5 sigma (sigma = sqrt(800 * 1/8 * 7/8) = 9.4).
  for (int c : count) EXPECT_NEAR(c, 100, 47);
}

TEST(TaskConfig, SequentialOrderCyclesTheSegments) {
  EXPECT_EQ(trial_segments(TrialOrder::kSequential, 3, 7, 1234), (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 2, 0}));
}

TEST(TaskConfig, UnknownKeyIsAnErrorWithFileLineAndKey) {
  TempDir dir;
  const std::string path = circle_with(dir, "seed: 1234", "sed: 1234");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":" + std::to_string(line_of(path, "sed: 1234")) + ":1: sed: unknown key, expected one of"),
            std::string::npos)
      << msg;
}

TEST(TaskConfig, WrongTypeIsAnErrorWithTheExpectedForm) {
  TempDir dir;
  const std::string path = circle_with(dir, "samples_per_trial: 1000", "samples_per_trial: many");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":" + std::to_string(line_of(path, "many")) +
                     ":22: trajectory.samples_per_trial: expected an integer in [2, 1000000], got 'many'"),
            std::string::npos)
      << msg;
}

TEST(TaskConfig, OutOfRangeIsAnErrorWithTheRange) {
  TempDir dir;
  const std::string path = circle_with(dir, "sample_period_s: 0.002", "sample_period_s: 2");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":" + std::to_string(line_of(path, "sample_period_s: 2")) +
                     ":20: trajectory.sample_period_s: expected a number in [0.0001, 0.1], got '2'"),
            std::string::npos)
      << msg;
}

TEST(TaskConfig, MissingRequiredKeyIsAnError) {
  TempDir dir;
  const std::string path = circle_with(dir, "controller: cerebellar\n", "");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("controller: expected a string, got nothing (required key missing)"), std::string::npos) << msg;
}

TEST(TaskConfig, BadTrialOrderListsTheChoices) {
  TempDir dir;
  const std::string path = circle_with(dir, "order: sequential", "order: shuffled");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find("trials.order: expected one of sequential, random_segment, got 'shuffled'"), std::string::npos)
      << msg;
}

TEST(TaskConfig, PerturbationScheduleByTrial) {
  TempDir dir;
  const std::string path = circle_with(
      dir, "perturbations: []",
      "perturbations:\n"
      "  - {type: payload, trials: [2, 3], mass_kg: 0.5, rod_length_m: 0.3}\n"
      "  - {type: push, trials: [3, 3], force_n: [0, 5, 0], start_s: 0.5, duration_s: 0.2}\n");
  const TaskConfig task = load_task(path);
  ASSERT_EQ(task.perturbations.size(), 2u);
  EXPECT_FALSE(task.perturbations_for(1).payload);
  ASSERT_TRUE(task.perturbations_for(2).payload);
  EXPECT_EQ(task.perturbations_for(2).payload->mass_kg, 0.5);
  EXPECT_FALSE(task.perturbations_for(2).push);
  ASSERT_TRUE(task.perturbations_for(3).push);
  EXPECT_EQ(task.perturbations_for(3).push->force_n[1], 5.0);
  EXPECT_FALSE(task.perturbations_for(4).payload);
}

TEST(TaskConfig, PerturbationWithAnUnknownParameterIsAnError) {
  TempDir dir;
  const std::string path =
      circle_with(dir, "perturbations: []", "perturbations:\n  - {type: payload, trials: [0, 1], mass: 0.5}\n");
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find("perturbations[0].mass: unknown key"), std::string::npos) << msg;
}

TEST(TaskConfig, ControllerParametersKeepTheirKindAndOrigin) {
  TempDir dir;
  const std::string path = circle_with(dir, kCircleCerebellar,
                                       "  cerebellar:\n    alpha: [0.75, 1.0]\n    ltp: 0.002\n"
                                       "    mode: fast\n    plastic: true");
  const TaskConfig task = load_task(path);
  const ParameterSet params = task.parameters_for("cerebellar");
  EXPECT_EQ(params.numbers("alpha", 2, {}, 0.0, 10.0), (std::vector<double>{0.75, 1.0}));
  EXPECT_EQ(params.number("ltp", 0.0, 0.0, 1.0), 0.002);
  EXPECT_EQ(params.text("mode", ""), "fast");
  EXPECT_TRUE(params.flag("plastic", false));
  EXPECT_TRUE(params.untaken().empty());
  // A plugin's own range check names the task file's line.
  const int line = line_of(path, "ltp: 0.002");
  try {
    params.number("ltp", 0.0, 0.0, 0.001);
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line) + ":10: controllers.cerebellar.ltp"),
              std::string::npos)
        << e.what();
  }
}

TEST(TaskConfig, RelativePathsResolveAgainstTheTaskFolder) {
  const TaskConfig task = load_task(kTasks + "eight.yaml");
  EXPECT_EQ(task.position_path,
            std::filesystem::path(kTasks + "../trajectories/eightTrajectory_1000samples_2seconds_r12_position.txt")
                .lexically_normal()
                .string());
  EXPECT_TRUE(std::filesystem::exists(task.arm.urdf_path));
}

// --- Bad input (docs/bad-input.md): each error names file:line:col, the key and the expected form.

// `from` -> `to` in the circle task; the error's "file:line:col: key" prefix is checked
// at the line holding `marker` and column `col`.
void expect_task_error(const std::string& from, const std::string& to, const std::string& marker, int col,
                       const std::string& rest) {
  TempDir dir;
  const std::string path = circle_with(dir, from, to);
  EXPECT_EQ(load_error(path), path + ":" + std::to_string(line_of(path, marker)) + ":" + std::to_string(col) + ": " + rest);
}

TEST(TaskConfigBadInput, MissingTaskFileIsNamed) {
  EXPECT_EQ(load_error("/nonexistent/task.yaml"),
            "/nonexistent/task.yaml: cannot open the file (expected a readable YAML file)");
}

TEST(TaskConfigBadInput, YamlSyntaxErrorNamesLineAndColumn) {
  TempDir dir;
  const std::string path = circle_with(dir, "seed: 1234", "seed: [1234");
  const std::string msg = load_error(path);
  EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find(": YAML syntax error: "), std::string::npos) << msg;
}

// `arm: <value>` in the circle task: refused as not an arm file, naming where it resolved.
void expect_arm_refused(const std::string& value, const std::string& resolved_name) {
  TempDir dir;
  const std::string path = circle_with(dir, "arm: " + kTasks + "../arm/baxter_left.yaml", "arm: " + value);
  EXPECT_EQ(load_error(path), path + ":" + std::to_string(line_of(path, "arm: " + value)) +
                                  ":6: arm: expected an existing arm configuration file, got '" + dir.path().string() +
                                  "/" + resolved_name + "'");
}

TEST(TaskConfigBadInput, MissingArmFileIsNamed) { expect_arm_refused("no_such_arm.yaml", "no_such_arm.yaml"); }

// NAME_MAX is 255 on Linux: the OS refuses the name (ENAMETOOLONG), found by fuzz_task_config.
TEST(TaskConfigBadInput, ArmNameTooLongForTheOsIsAMissingFile) {
  const std::string name(300, 'a');
  expect_arm_refused(name, name);
}

TEST(TaskConfigBadInput, ArmPathThatIsAFolderIsRefused) { expect_arm_refused(".", ""); }

TEST(TaskConfigBadInput, UnknownNestedKeyNamesItsPath) {
  expect_task_error("samples_per_trial: 1000", "samples_per_trial: 1000\n  sample_rate_hz: 500", "sample_rate_hz", 3,
                    "trajectory.sample_rate_hz: unknown key, expected one of position, sample_period_s, "
                    "samples_per_trial, velocity");
}

TEST(TaskConfigBadInput, ScalarWhereAMappingBelongs) {
  // "trials: 500" where trials is {count, order, segments}.
  expect_task_error("trials:\n  count: 500          # the paper's 1000 s\n  order: sequential\n", "trials: 500\n",
                    "trials: 500", 9, "trials: expected a mapping, got '500'");
}

TEST(TaskConfigBadInput, FractionalTrialCountIsNotAnInteger) {
  expect_task_error("count: 500", "count: 2.5", "count: 2.5", 10,
                    "trials.count: expected an integer in [1, 1000000], got '2.5'");
}

TEST(TaskConfigBadInput, QuotedNumberIsText) {
  expect_task_error("sample_period_s: 0.002", "sample_period_s: \"0.002\"", "sample_period_s", 20,
                    "trajectory.sample_period_s: expected a number in [0.0001, 0.1], got '0.002'");
}

TEST(TaskConfigBadInput, NanIsNotANumber) {
  expect_task_error("aligned_delay_s: 0.05", "aligned_delay_s: .nan", "aligned_delay_s", 20,
                    "metrics.aligned_delay_s: expected a number in [0, 1], got '.nan'");
}

TEST(TaskConfigBadInput, PerturbationWithoutTypeListsTheTypes) {
  TempDir dir;
  const std::string path = circle_with(dir, "perturbations: []", "perturbations:\n  - {trials: [0, 1]}\n");
  const std::string msg = load_error(path);
  // The list of types grows with the perturbations the arm offers: its start and the end are fixed.
  EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line_of(path, "{trials")) +
                          ":5: perturbations[0].type: expected one of payload, elastic_band, push, block",
                      0),
            0u)
      << msg;
  EXPECT_NE(msg.find(", got nothing"), std::string::npos) << msg;
}

TEST(TaskConfigBadInput, PerturbationTrialsBackwardsAreRefused) {
  expect_task_error("perturbations: []", "perturbations:\n  - {type: push, trials: [5, 2], force_n: [0, 1, 0]}\n",
                    "[5, 2]", 26,
                    "perturbations[0].trials: expected [first, last] whole trial numbers with first <= last, got a "
                    "list of 2");
}

TEST(TaskConfigBadInput, PayloadOutOfRangeNamesTheRange) {
  expect_task_error("perturbations: []", "perturbations:\n  - {type: payload, trials: [0, 1], mass_kg: 200}\n",
                    "mass_kg: 200", 46, "perturbations[0].mass_kg: expected a number in [0, 20], got '200'");
}

TEST(TaskConfigBadInput, ZeroBlockNormalIsNotADirection) {
  expect_task_error("perturbations: []",
                    "perturbations:\n  - {type: block, trials: [0, 1], point_m: [0, 0, 0], normal: [0, 0, 0]}\n",
                    "normal: [0", 63,
                    "perturbations[0].normal: expected a non-zero direction [x, y, z], got a list of 3");
}

// 100 Hz: a quarter of the 2 ms loop's Nyquist rate (the reader's bound).
TEST(TaskConfigBadInput, PushFrequencyAboveTheLoopsBoundNamesTheRange) {
  expect_task_error("perturbations: []",
                    "perturbations:\n  - {type: push, trials: [0, 1], force_n: [0, 0, 4], frequency_hz: 200}\n",
                    "frequency_hz: 200", 68,
                    "perturbations[0].frequency_hz: expected a number in [0, 100], got '200'");
}

// A wall appears at start_s into its trials: a negative time is before the trial exists.
TEST(TaskConfigBadInput, NegativeBlockStartNamesTheRange) {
  expect_task_error("perturbations: []",
                    "perturbations:\n  - {type: block, trials: [0, 1], point_m: [0, 0, 0], start_s: -1}\n",
                    "start_s: -1", 64,
                    "perturbations[0].start_s: expected a number in [0, 1000], got '-1'");
}

TEST(TaskConfigBadInput, ControllerParameterMappingIsNotAValue) {
  expect_task_error(kCircleCerebellar, "  cerebellar: {alpha: {a: 1}}", "alpha", 23,
                    "controllers.cerebellar.alpha: expected a number, a list of numbers, a string or true/false, "
                    "got a mapping");
}

// Loads circle.yaml with the shipped arm file edited (`from` -> `to`); the error must name the
// arm file, the line holding `to` and `column`, then `message`.
void expect_arm_file_error(const std::string& from, const std::string& to, int column, const std::string& message) {
  TempDir dir;
  std::string arm = read_text(kTasks + "../arm/baxter_left.yaml");
  arm.replace(arm.find("urdf: ../"), 9, "urdf: " + kTasks + "../../config/");
  ASSERT_NE(arm.find(from), std::string::npos) << from;
  arm.replace(arm.find(from), from.size(), to);
  const std::string arm_path = dir.write("arm.yaml", arm);
  const std::string path = circle_with(dir, "arm: " + kTasks + "../arm/baxter_left.yaml", "arm: " + arm_path);
  EXPECT_EQ(load_error(path),
            arm_path + ":" + std::to_string(line_of(arm_path, to)) + ":" + std::to_string(column) + ": " + message);
}

TEST(TaskConfigBadInput, ArmFileWithTheWrongNumberOfSpringsIsNamed) {
  expect_arm_file_error("[843, 843, 843, 843, 250, 250, 250]", "[843, 843, 843, 843, 250, 250]", 25,
                        "sea.stiffness_nm_per_rad: expected a list of 7 numbers in [0, 1e+06], got a list of 6");
}

// Stiffness 0 is a rigid joint, which needs no rotor: the loader takes it, with rotor inertia 0.
TEST(TaskConfig, ArmFileTakesARigidJointWithoutARotor) {
  TempDir dir;
  std::string arm = read_text(kTasks + "../arm/baxter_left.yaml");
  arm.replace(arm.find("urdf: ../"), 9, "urdf: " + kTasks + "../../config/");
  arm.replace(arm.find("[843, 843, 843, 843, 250, 250, 250]"), 35, "[0, 843, 843, 843, 250, 250, 250]");
  arm.replace(arm.find("[0.05, 0.05,"), 12, "[0.0, 0.05,");
  const std::string arm_path = dir.write("arm.yaml", arm);
  const sim::ArmConfig loaded = load_arm_config(arm_path);
  EXPECT_EQ(loaded.sea[0].stiffness_nm_per_rad, 0.0);
  EXPECT_EQ(loaded.sea[0].rotor_inertia_kgm2, 0.0);
  EXPECT_EQ(loaded.sea[1].stiffness_nm_per_rad, 843.0);
}

// A joint with a spring needs a rotor: rotor inertia 0 beside a stiffness > 0 is refused.
TEST(TaskConfigBadInput, ArmFileWithASpringButNoRotorIsNamed) {
  expect_arm_file_error("[0.05, 0.05,", "[0.0, 0.05,", 23,
                        "sea.rotor_inertia_kgm2[0] (left_s0): expected a number in [1e-06, 100] for a joint with a "
                        "spring (stiffness > 0; 0 only for a rigid joint), got 0");
}

TEST(TaskConfigBadInput, ArmFileWithANonPositiveStepCapIsNamed) {
  expect_arm_file_error("integrator_max_step_s: 2.0e-3", "integrator_max_step_s: 0", 24,
                        "integrator_max_step_s: expected a number in [1e-06, 1], got '0'");
}

TEST(TaskConfigBadInput, ArmFileWithAnUnknownIntegratorListsTheChoices) {
  expect_arm_file_error("integrator: ros2", "integrator: euler", 13,
                        "integrator: expected one of ros2, rk_merson, semi_explicit_euler2, got 'euler'");
}

TEST(TaskConfigBadInput, ArmFileWithAUrdfNameTooLongForTheOsIsNamed) {
  const std::string name(300, 'u');
  TempDir dir;
  const std::string arm_path = dir.write("arm.yaml", "urdf: " + name + "\n");
  const std::string path = circle_with(dir, "arm: " + kTasks + "../arm/baxter_left.yaml", "arm: " + arm_path);
  EXPECT_EQ(load_error(path), arm_path + ":1:7: urdf: expected an existing URDF file, got '" + dir.path().string() +
                                  "/" + name + "' (relative paths resolve against " + arm_path + "'s folder)");
}

// The name is trials.csv's second cell and part of the default runs/ folder: a comma or a line
// break split the row (and resume then refused its own file), `../` wrote outside runs/.
TEST(TaskConfigBadInput, ANameOutsideTheSafeCharactersIsRefused) {
  TempDir dir;
  for (const std::string name : {"\"a,b\"", "\"a\\nb\"", "../../escape", "a/b", ".hidden", "\"two words\""}) {
    const std::string path = circle_with(dir, "name: circle", "name: " + name);
    const std::string msg = load_error(path);
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line_of(path, "name: ")) + ":7: name: expected", 0), 0u)
        << name << ": " << msg;
    EXPECT_NE(msg.find("1 to 64 letters, digits, '_', '-' or '.', not starting with '.' or '-'"), std::string::npos)
        << msg;
  }
  // No name: the file's; one that is not safe says to give a name.
  std::string text = read_text(circle_with(dir, "name: circle\n", ""));
  const std::string unnamed = dir.write("circle, copy.yaml", text);
  EXPECT_EQ(load_error(unnamed), unnamed + ": name: expected 1 to 64 letters, digits, '_', '-' or '.', not starting "
                                           "with '.' or '-', got 'circle, copy' (the file's name, used when the task "
                                           "gives no name:): it names trials.csv's rows and the runs/ folder");
  EXPECT_EQ(load_task(circle_with(dir, "name: circle", "name: circle_v2.1-b")).name, "circle_v2.1-b");
}

}  // namespace
}  // namespace purkinje::app
