// Nothing learned is lost: a run killed with SIGKILL mid-trial resumes from its last
// checkpoint with the checkpoint's weights bit for bit, its trial count and whole CSV rows;
// and every way a checkpoint can be wrong gets its own exact error. A reduced network
// (3 receptive fields per variable, 5 cells per side) keeps each run to about a second.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using purkinje::app::testing::ChildProcess;
using purkinje::app::testing::joined;
using purkinje::app::testing::lines_of;
using purkinje::app::testing::read_text;
using purkinje::app::testing::run_program;
using purkinje::app::testing::TempDir;

const std::string kSource = PURKINJE_SOURCE_DIR;
constexpr int kTrials = 8;
constexpr int kEvery = 2;
constexpr std::size_t kSamplesPerTrial = 1000;  // the circle's: 2 s at 500 Hz
constexpr double kBoundS = 300.0;               // only ends a test whose run hangs

// The checkpoint's own checksum (FNV-1a 64), to compare files and forge records.
std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char b : bytes) {
    h ^= b;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex64(std::uint64_t x) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(x));
  return text;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A record's body re-sealed with a valid checksum line, as the program writes it.
std::string sealed(const std::string& body) { return body + "fnv1a64 " + hex64(fnv1a64(body)) + "\n"; }
std::string body_of(const std::string& record) { return record.substr(0, record.rfind("fnv1a64 ")); }

std::string value_of(const std::string& record, const std::string& key) {
  for (const std::string& line : lines_of(record))
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
  return "";
}

// summary.json's value of "key" (quotes stripped), the first after "section" when given.
std::string json_field(const std::string& json, const std::string& key, const std::string& section = "") {
  const std::size_t from = section.empty() ? 0 : json.find("\"" + section + "\"");
  if (from == std::string::npos) return "";
  const std::string marker = "\"" + key + "\": ";
  const std::size_t at = json.find(marker, from);
  if (at == std::string::npos) return "";
  const std::size_t start = at + marker.size();
  std::string value = json.substr(start, json.find_first_of(",\n}", start) - start);
  if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
  return value;
}

std::string task_yaml(int cells_per_side) {
  std::string text = read_text(kSource + "/config/tasks/circle.yaml");
  text = std::regex_replace(text, std::regex(R"(\.\./)"), kSource + "/config/");
  text = std::regex_replace(text, std::regex(R"(count: 500[^\n]*)"), "count: " + std::to_string(kTrials));
  text = std::regex_replace(text, std::regex(R"(  cerebellar:\n    pipeline: auto\n)"),
                            "  cerebellar:\n    pipeline: auto\n    mf_per_variable: 3\n    cells_per_side: " +
                                std::to_string(cells_per_side) + "\n");
  EXPECT_NE(text.find("cells_per_side"), std::string::npos) << "circle.yaml's cerebellar line changed";
  return text + "checkpoint: {every_trials: " + std::to_string(kEvery) + "}\n";
}

bool wait_for(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kBoundS);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::size_t rows_of(const fs::path& csv) { return lines_of(read_text(csv)).size(); }

class Resume : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = dir_.write("task.yaml", task_yaml(5));
    out_ = dir_.path() / "run";
  }

  // Starts the run and kills it with `signal` in the trial after the first checkpoint: the
  // checkpoint after kEvery trials exists and trials.csv has that trial's row past it.
  void start_and_kill(int signal) {
    ChildProcess run(PURKINJE_PROGRAM, {"run", task_, "--out", out_.string(), "--telemetry", "all"}, kSource,
                     (dir_.path() / "killed.log").string());
    ASSERT_TRUE(run.started());
    const fs::path progress = out_ / "checkpoint" / "progress.txt";
    bool exited = false;  // a run that dies on its own fails the test at once, not at the bound
    ASSERT_TRUE(wait_for([&] {
      exited = run.wait_exit(0.0).has_value();
      return exited || (fs::exists(progress) && rows_of(out_ / "trials.csv") >= 1 + kEvery + 1);
    })) << read_text(dir_.path() / "killed.log");
    ASSERT_FALSE(exited) << read_text(dir_.path() / "killed.log");
    run.signal(signal);
    ASSERT_TRUE(run.wait_exit(kBoundS).has_value());
  }

  std::string resume_error() {
    const auto r = run_program("run --resume '" + out_.string() + "'", dir_);
    EXPECT_EQ(r.exit_code, 2) << joined(r.err_lines);
    return r.err_lines.empty() ? "" : r.err_lines.back();
  }

  TempDir dir_;
  std::string task_;
  fs::path out_;
};

TEST_F(Resume, AfterSigkillMidTrialItContinuesFromTheCheckpointWithNothingTornOrTwice) {
  ASSERT_NO_FATAL_FAILURE(start_and_kill(SIGKILL));
  const std::string progress = read_text(out_ / "checkpoint" / "progress.txt");
  const std::uint64_t done = std::stoull(value_of(progress, "trials_done"));
  ASSERT_GE(done, static_cast<std::uint64_t>(kEvery));
  ASSERT_LT(done, static_cast<std::uint64_t>(kTrials));
  const std::string checkpoint_state = read_bytes(out_ / "checkpoint" / value_of(progress, "state_file"));
  ASSERT_FALSE(checkpoint_state.empty());
  const std::vector<std::string> rows_before = lines_of(read_text(out_ / "trials.csv"));
  // What a crash inside a write would leave: a row without its newline.
  std::ofstream(out_ / "trials.csv", std::ios::app) << std::to_string(rows_before.size() - 1) << ",circle,cereb";

  const auto r = run_program("run --resume '" + out_.string() + "'", dir_);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);

  // The controller restored the checkpoint's weights bit for bit (saved again, same bytes).
  const std::string summary = read_text(out_ / "summary.json");
  EXPECT_EQ(json_field(summary, "restored_state_fnv1a64"), hex64(fnv1a64(checkpoint_state)));
  EXPECT_EQ(json_field(summary, "resumes"), "1");
  EXPECT_EQ(json_field(summary, "resumed_at_trial"), std::to_string(done));
  EXPECT_EQ(json_field(summary, "trials", "totals"), std::to_string(kTrials));
  EXPECT_EQ(json_field(summary, "interrupted", "totals"), "false");

  // trials.csv: the header, then trials 0..kTrials-1 once each, every row whole; the rows
  // before the checkpoint are the killed run's, unchanged.
  const std::vector<std::string> rows = lines_of(read_text(out_ / "trials.csv"));
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kTrials + 1));
  const auto columns = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  for (int t = 0; t < kTrials; ++t) {
    const std::string& row = rows[static_cast<std::size_t>(t) + 1];
    EXPECT_EQ(row.substr(0, row.find(',')), std::to_string(t)) << row;
    EXPECT_EQ(columns(row), columns(rows[0])) << row;
  }
  for (std::size_t i = 0; i <= done; ++i) EXPECT_EQ(rows[i], rows_before[i]);

  // telemetry.csv: every tick of the whole run once, in order, every row whole.
  const std::vector<std::string> telemetry = lines_of(read_text(out_ / "telemetry.csv"));
  ASSERT_EQ(telemetry.size(), kTrials * kSamplesPerTrial + 1);
  for (std::size_t i = 1; i < telemetry.size(); ++i) {
    ASSERT_EQ(telemetry[i].substr(0, telemetry[i].find(',')), std::to_string(i - 1));
    ASSERT_EQ(columns(telemetry[i]), columns(telemetry[0])) << "telemetry row " << i;
  }
  EXPECT_FALSE(fs::exists(out_ / "telemetry.resumed.csv"));

  // The run ended with a checkpoint of its last trial: there is nothing left to resume.
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + (out_ / "checkpoint" / "progress.txt").string() +
                                ": the run had done all its " + std::to_string(kTrials) +
                                " trials at its last checkpoint: nothing to resume");
}

class BadCheckpoint : public Resume {
 protected:
  void SetUp() override {
    Resume::SetUp();
    ASSERT_NO_FATAL_FAILURE(start_and_kill(SIGTERM));  // interrupted, exit 130: a checkpoint to resume
    progress_ = out_ / "checkpoint" / "progress.txt";
    state_ = out_ / "checkpoint" / value_of(read_text(progress_), "state_file");
    ASSERT_TRUE(fs::exists(state_));
  }
  fs::path progress_, state_;
};

TEST_F(BadCheckpoint, NoCheckpoint) {
  fs::remove_all(out_ / "checkpoint");
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + progress_.string() +
                                ": no checkpoint: the run stopped before its first (every checkpoint.every_trials "
                                "trials; 0 turns them off)");
}

TEST_F(BadCheckpoint, NotARunFolder) {
  fs::remove(out_ / "run-record.txt");
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + (out_ / "run-record.txt").string() +
                                ": no such file: not a run folder of `purkinje run` (or of one older than --resume)");
}

TEST_F(BadCheckpoint, TruncatedProgress) {
  const std::string text = read_text(progress_);
  write_bytes(progress_, text.substr(0, text.size() / 2));
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + progress_.string() +
                                ": truncated: expected a last line 'fnv1a64 <16 hex digits>'");
}

TEST_F(BadCheckpoint, BadProgressChecksum) {
  const std::string text = read_text(progress_);
  const std::string body = body_of(text);
  std::string changed = std::regex_replace(body, std::regex("trials_done [0-9]+"), "trials_done 1");
  write_bytes(progress_, changed + text.substr(body.size()));
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + progress_.string() + ": bad checksum (file corrupt): fnv1a64 " +
                                value_of(text, "fnv1a64") + ", the content's is " + hex64(fnv1a64(changed)));
}

TEST_F(BadCheckpoint, WrongVersion) {
  const std::string body = body_of(read_text(progress_));
  write_bytes(progress_, sealed(std::regex_replace(body, std::regex("^version 1"), "version 2")));
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + progress_.string() +
                                ":1: version: expected 1, got 2 (written by another purkinje version)");
}

TEST_F(BadCheckpoint, StateChecksumMismatch) {
  std::string bytes = read_bytes(state_);
  const std::string stored = value_of(read_text(progress_), "state_fnv1a64");
  bytes[bytes.size() / 2] ^= 0x01;  // one bit of one weight
  write_bytes(state_, bytes);
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + state_.string() + ": checksum mismatch: fnv1a64 " +
                                hex64(fnv1a64(bytes)) + ", " + progress_.string() + " says " + stored +
                                " (file corrupt or from another checkpoint)");
}

TEST_F(BadCheckpoint, TruncatedState) {
  std::string bytes = read_bytes(state_);
  const std::string stored = value_of(read_text(progress_), "state_fnv1a64");
  bytes.resize(bytes.size() - 8);
  write_bytes(state_, bytes);
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + state_.string() + ": checksum mismatch: fnv1a64 " +
                                hex64(fnv1a64(bytes)) + ", " + progress_.string() + " says " + stored +
                                " (file corrupt or from another checkpoint)");
}

// A state of another network size, with a progress record that vouches for it: the weights
// file's own check refuses it, naming both sizes.
TEST_F(BadCheckpoint, WrongNetworkSize) {
  const std::string other_task = dir_.write("other.yaml", task_yaml(4));
  const fs::path other = dir_.path() / "other";
  const auto r = run_program("run '" + other_task + "' --trials 1 --telemetry none --out '" + other.string() + "'", dir_);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::string bytes = read_bytes(other / "controller_state.bin");
  write_bytes(state_, bytes);
  const std::string body = body_of(read_text(progress_));
  write_bytes(progress_, sealed(std::regex_replace(body, std::regex("state_fnv1a64 [0-9a-f]+"),
                                                   "state_fnv1a64 " + hex64(fnv1a64(bytes)))));
  EXPECT_EQ(resume_error(), "purkinje: --resume: cerebellar weights file " + state_.string() +
                                ": network size joints=6 mf_per_variable=3 cells_per_side=4, expected joints=6 "
                                "mf_per_variable=3 cells_per_side=5");
}

TEST_F(BadCheckpoint, TaskChangedSince) {
  const std::string before = read_text(task_);
  const std::string run_fnv = value_of(read_text(out_ / "run-record.txt"), "task_fnv1a64");
  std::ofstream(task_, std::ios::app) << "# edited\n";
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + task_ + ": the task changed since the run in " + out_.string() +
                                " started (fnv1a64 " + hex64(fnv1a64(before + "# edited\n")) + ", the run's " + run_fnv +
                                "): restore it, or start a new run");
}

// A checkpoint whose task hash is not its run record's: the message gave the file's hash and
// the record's, which are then equal, and called it a changed task.
TEST_F(BadCheckpoint, ProgressOfAnotherTaskNamesBothHashes) {
  const std::string run_fnv = value_of(read_text(out_ / "run-record.txt"), "task_fnv1a64");
  const std::string other = run_fnv == "0123456789abcdef" ? "fedcba9876543210" : "0123456789abcdef";
  const std::string body = body_of(read_text(progress_));
  write_bytes(progress_, sealed(std::regex_replace(body, std::regex("task_fnv1a64 [0-9a-f]+"), "task_fnv1a64 " + other)));
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + progress_.string() + ": task_fnv1a64 " + other +
                                ", expected the run's " + run_fnv +
                                " (run-record.txt): a checkpoint of another run's task; start a new run");
}

// The task file alone was hashed: a run resumed on an edited arm or trajectory file spliced
// two experiments into one trials.csv. The task here names copies of both, edited after the kill.
class ChangedInput : public Resume {
 protected:
  void SetUp() override {
    out_ = dir_.path() / "run";
    const std::string trajectory = "horizontalCircle_1000samples_2seconds_r12_position.txt";
    position_ = dir_.write(trajectory, read_text(kSource + "/config/trajectories/" + trajectory));
    arm_ = dir_.write("arm.yaml", std::regex_replace(read_text(kSource + "/config/arm/baxter_left.yaml"),
                                                     std::regex(R"(urdf: \.\./)"), "urdf: " + kSource + "/config/"));
    std::string text = task_yaml(5);
    text = std::regex_replace(text, std::regex("\narm: [^\n]*"), "\narm: " + arm_);
    text = std::regex_replace(text, std::regex("position: [^\n]*_position\\.txt"), "position: " + position_);
    task_ = dir_.write("task.yaml", text);
    ASSERT_NO_FATAL_FAILURE(start_and_kill(SIGTERM));
  }
  std::string position_, arm_;
};

TEST_F(ChangedInput, AnArmOrTrajectoryFileChangedSinceTheRunStartedIsRefused) {
  const std::string record = read_text(out_ / "run-record.txt");
  const std::string position = read_text(position_);
  const std::string edited = position.substr(0, position.size() - 2) + "8\n";  // the last sample's w2, 1e-10 rad
  write_bytes(position_, edited);
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + position_ + ": the position file changed since the run in " +
                                out_.string() + " started (fnv1a64 " + hex64(fnv1a64(edited)) + ", the run's " +
                                value_of(record, "input_position").substr(0, 16) + "): restore it, or start a new run");
  write_bytes(position_, position);
  const std::string arm = read_text(arm_);
  std::ofstream(arm_, std::ios::app) << "# edited\n";
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + arm_ + ": the arm file changed since the run in " + out_.string() +
                                " started (fnv1a64 " + hex64(fnv1a64(arm + "# edited\n")) + ", the run's " +
                                value_of(record, "input_arm").substr(0, 16) + "): restore it, or start a new run");
  EXPECT_EQ(value_of(record, "input_urdf").substr(17), kSource + "/config/baxter/baxter.urdf");
}

// The arm file names its identified dynamics by path: an edited parameter file moves the arm as
// surely as an edited arm file, and is refused the same way.
class ChangedDynamics : public Resume {
 protected:
  void SetUp() override {
    out_ = dir_.path() / "run";
    dynamics_ = dir_.write("identified.yaml", read_text(kSource + "/config/arm/identified/baxter_left.yaml"));
    std::string arm = read_text(kSource + "/config/arm/baxter_left_identified.yaml");
    arm = std::regex_replace(arm, std::regex(R"(urdf: \.\./)"), "urdf: " + kSource + "/config/");
    arm = std::regex_replace(arm, std::regex("dynamics: [^\n]*"), "dynamics: " + dynamics_);
    const std::string arm_file = dir_.write("arm.yaml", arm);
    task_ = dir_.write("task.yaml", std::regex_replace(task_yaml(5), std::regex("\narm: [^\n]*"), "\narm: " + arm_file));
    ASSERT_NO_FATAL_FAILURE(start_and_kill(SIGTERM));
  }
  std::string dynamics_;
};

TEST_F(ChangedDynamics, AnIdentifiedDynamicsFileChangedSinceTheRunStartedIsRefused) {
  const std::string record = read_text(out_ / "run-record.txt");
  EXPECT_EQ(value_of(record, "input_dynamics").substr(17), dynamics_);
  const std::string dynamics = read_text(dynamics_);
  std::ofstream(dynamics_, std::ios::app) << "# edited\n";
  EXPECT_EQ(resume_error(), "purkinje: --resume: " + dynamics_ + ": the dynamics file changed since the run in " +
                                out_.string() + " started (fnv1a64 " + hex64(fnv1a64(dynamics + "# edited\n")) +
                                ", the run's " + value_of(record, "input_dynamics").substr(0, 16) +
                                "): restore it, or start a new run");
}

TEST(CheckpointKey, ABadValueNamesFileLineAndTheExpectedForm) {
  TempDir dir;
  const std::string task = dir.write("task.yaml", std::regex_replace(task_yaml(5), std::regex("every_trials: 2"),
                                                                     "every_trials: -1"));
  const auto r = run_program("run '" + task + "' --out '" + (dir.path() / "out").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_FALSE(r.err_lines.empty());
  const std::size_t line = lines_of(task_yaml(5)).size();  // the key is the file's last line
  EXPECT_EQ(r.err_lines.back(), "purkinje: " + task + ":" + std::to_string(line) +
                                    ":28: checkpoint.every_trials: expected an integer in [0, 1000000], got '-1'");
}

}  // namespace
