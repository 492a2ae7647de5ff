// `purkinje experiment compliance --quick` end to end: every stage runs as its own process, and the
// report's frontier and contact tables hold exactly the numbers the stages' own trials.csv and
// forces.csv give; the obstacle's contact starts no earlier than the wall appears; the cerebellum
// after the payload and band learnt them from the circle's weights.
#include <gtest/gtest.h>

#include <filesystem>

#include "compliance_tables.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {
namespace {

namespace fs = std::filesystem;

// One run (about 100 s on a loaded 2-core machine) for all the checks.
TEST(ExperimentCompliance, QuickRunsEveryStageAndItsTablesHoldTheStagesOwnNumbers) {
  TempDir dir;
  const fs::path out = dir.path() / "compliance";
  const ProgramResult r = run_program("experiment compliance --quick --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  ASSERT_TRUE(fs::exists(out / "RESULTS.md"));
  EXPECT_TRUE(fs::exists(out / "results" / "compliance_frontier.png"));
  expect_compliance_tables(read_text(out / "RESULTS.md"), out, {"learn-circle-cerebellar", "learn-eight-cerebellar"});
}

}  // namespace
}  // namespace purkinje::app::testing
