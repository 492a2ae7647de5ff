// `experiment sweep --executor slurm` against a real one-node Slurm (tests/slurm/cluster.sh,
// started and stopped by the ctest fixture): the same stages as `--executor local`, the same
// results bit for bit (the timing column aside), and a failing stage reported with its log.
// Skips, saying why, when the machine has no Slurm (scripts/install-deps.sh --test installs it).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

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
  timed_run("experiment sweep '" + small_sweep(dir, "[0.0, 1000]") + "' --out '" + out.string() + "' --executor slurm", dir, r);
  EXPECT_EQ(r.exit_code, 1);
  const std::string err = joined(r.err_lines);
  EXPECT_NE(err.find("stage point-1-seed-2: FAILED (exit code 2), see " + (out / "point-1-seed-2" / "run.log").string()),
            std::string::npos) << err;
  EXPECT_NE(read_text(out / "point-1-seed-2" / "run.log").find("command_smoothing_s"), std::string::npos);
  for (const char* done : {"point-0-seed-1", "point-0-seed-2"})
    EXPECT_EQ(trials_column(out / done / "trials.csv", "mae_rad").size(), 3u) << done;
}

}  // namespace
}  // namespace purkinje::app::testing
