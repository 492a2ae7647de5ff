// `experiment sweep --executor slurm` against a real one-node Slurm (tests/slurm/cluster.sh,
// started and stopped by the ctest fixture): the same stages as `--executor local`, the same
// results bit for bit (the timing column aside), and a failing stage reported with its log.
// Skips, saying why, when the machine has no Slurm (scripts/install-deps.sh --test installs it).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "sweep_fixture.hpp"

namespace purkinje::app::testing {
namespace {

namespace fs = std::filesystem;

class SlurmSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* cluster = std::getenv("PURKINJE_SLURM_CLUSTER");
    if (cluster == nullptr) GTEST_SKIP() << "PURKINJE_SLURM_CLUSTER is not set (run through ctest, which starts the cluster)";
    if (fs::exists(fs::path(cluster) / "skip")) GTEST_SKIP() << read_text(fs::path(cluster) / "skip");
    ASSERT_TRUE(fs::exists(fs::path(cluster) / "slurm.conf")) << "the cluster fixture did not start: see " << cluster;
    ::setenv("SLURM_CONF", (fs::path(cluster) / "slurm.conf").c_str(), 1);
  }
};

double timed_run(const std::string& args, const TempDir& dir, ProgramResult& r) {
  const auto start = std::chrono::steady_clock::now();
  r = run_program(args, dir);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST_F(SlurmSweep, ResultsEqualTheLocalRunBitForBit) {
  TempDir dir;
  const std::string sweep = small_sweep(dir);
  const fs::path local = dir.path() / "local", slurm = dir.path() / "slurm";
  ProgramResult r;
  const double local_s = timed_run("experiment sweep '" + sweep + "' --out '" + local.string() + "' --jobs 2", dir, r);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const double slurm_s = timed_run("experiment sweep '" + sweep + "' --out '" + slurm.string() + "' --executor slurm", dir, r);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  EXPECT_NE(joined(r.err_lines).find("submitted 4 stages to Slurm as job"), std::string::npos) << joined(r.err_lines);
  for (const std::string& stage : sweep_stages()) {
    EXPECT_EQ(lines_of(read_text(slurm / stage / "trials.csv")).size(), 4u) << stage;
    EXPECT_EQ(results_without_timing(slurm / stage / "trials.csv"), results_without_timing(local / stage / "trials.csv"))
        << stage;
  }
  EXPECT_EQ(read_text(slurm / "sweep.csv"), read_text(local / "sweep.csv"));
  std::printf("2x2 sweep, 3 trials per stage: local --jobs 2 %.1f s, slurm (one node, 2 CPUs) %.1f s\n", local_s, slurm_s);
}

TEST_F(SlurmSweep, FailingStageIsReportedWithItsLogAndTheOthersFinish) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  ProgramResult r;
  timed_run("experiment sweep '" + leaky_sweep(dir) + "' --out '" + out.string() + "' --executor slurm", dir, r);
  EXPECT_EQ(r.exit_code, 1);
  const std::string err = joined(r.err_lines);
  EXPECT_NE(err.find("stage point-1-seed-2: FAILED (exit code 1), see " + (out / "point-1-seed-2" / "run.log").string()),
            std::string::npos) << err;
  EXPECT_NE(read_text(out / "point-1-seed-2" / "run.log").find("resident memory grew"), std::string::npos);
  for (const char* done : {"point-0-seed-1", "point-0-seed-2"})
    EXPECT_EQ(trials_column(out / done / "trials.csv", "mae_rad").size(), 3u) << done;
}

// A partition the cluster lacks: sbatch refuses, and its reason is the command's one-line error.
TEST_F(SlurmSweep, SbatchRefusalIsOneLineWithSlurmsReason) {
  TempDir dir;
  ProgramResult r;
  timed_run("experiment sweep '" + small_sweep(dir) + "' --out '" + (dir.path() / "out").string() +
                "' --executor slurm --sbatch-option=--partition=no-such-partition",
            dir, r);
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_FALSE(r.err_lines.empty());
  EXPECT_NE(joined(r.err_lines).find("sbatch: refused the stages' job array (exit 1): sbatch: error: invalid partition"),
            std::string::npos) << joined(r.err_lines);
}

// One stage at a time (slurm.max_running: 1): SIGTERM once a stage has finished cancels the
// array with the others unfinished; --resume submits exactly those. Slurm picks the order in
// which an array's tasks run, so the test waits for whichever finishes first.
TEST_F(SlurmSweep, ResumeAfterACancelledArraySubmitsOnlyWhatIsMissing) {
  TempDir dir;
  const std::string sweep = small_sweep(dir);
  std::ofstream(sweep, std::ios::app) << "slurm: {max_running: 1}\n";
  const fs::path out = dir.path() / "out";
  const auto finished = [&] {
    std::vector<std::string> done;
    for (const std::string& stage : sweep_stages())
      if (fs::exists(out / stage / "exit_code")) done.push_back(stage);
    return done;
  };
  {
    ChildProcess run(PURKINJE_PROGRAM, {"experiment", "sweep", sweep, "--out", out.string(), "--executor", "slurm"},
                     dir.path().string(), (dir.path() / "first.log").string());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    while (finished().empty() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ASSERT_FALSE(finished().empty()) << read_text(dir.path() / "first.log");
    run.signal(SIGTERM);
    EXPECT_EQ(run.wait_exit(30.0), std::optional<int>(130)) << read_text(dir.path() / "first.log");
  }
  const std::string first = read_text(dir.path() / "first.log");
  EXPECT_NE(first.find("the Slurm jobs are cancelled"), std::string::npos) << first;
  const std::vector<std::string> kept = finished();
  ASSERT_LT(kept.size(), sweep_stages().size()) << "cancelled before every stage ran: " << first;
  ProgramResult r;
  timed_run("experiment sweep '" + sweep + "' --out '" + out.string() + "' --executor slurm --resume", dir, r);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::string err = joined(r.err_lines);
  const std::size_t missing = sweep_stages().size() - kept.size();
  EXPECT_NE(err.find("submitted " + std::to_string(missing) + " stages to Slurm"), std::string::npos) << err;
  for (const std::string& stage : kept)
    EXPECT_EQ(err.find("stage " + stage + ":"), std::string::npos) << stage << " kept, not run again: " << err;
  for (const std::string& stage : sweep_stages())
    EXPECT_EQ(trials_column(out / stage / "trials.csv", "mae_rad").size(), 3u) << stage;
}

}  // namespace
}  // namespace purkinje::app::testing
