// gnuplot (and valgrind) run without a shell: an argument reaches the program as it is, and a
// run's folder whose name holds a quote, a space, `$(...)` and a newline gets its plots, with
// nothing in its name run as a command (run/child_program.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "experiment/figures.hpp"
#include "program_runner.hpp"
#include "run/child_program.hpp"
#include "run/plots.hpp"
#include "run/trials_csv.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::TempDir;

// Were the name handed to a shell, `$(touch hacked)` would create the file `hacked`.
const std::string kNastyName = "it's a $(touch hacked) run\nfolder";

bool hacked(const TempDir& dir) { return fs::exists(dir.path() / "hacked") || fs::exists("hacked"); }

TEST(ChildProgram, AnArgumentReachesTheProgramAsItIsAndItsExitCodeComesBack) {
  TempDir dir;
  const int code = run_program({"sh", "-c", "printf '%s' \"$1\" > seen.txt; exit 3", "sh", kNastyName},
                               dir.path().string(), "log.txt");
  EXPECT_EQ(code, 3);
  EXPECT_EQ(read_text(dir.path() / "seen.txt"), kNastyName);
  EXPECT_FALSE(hacked(dir));
  EXPECT_EQ(run_program({"purkinje-no-such-program"}, dir.path().string(), "log.txt"), -1);
}

TEST(ChildProgram, AQuoteInAGnuplotStringIsDoubled) {
  EXPECT_EQ(gnuplot_quoted("trials.csv"), "'trials.csv'");
  EXPECT_EQ(gnuplot_quoted("it's"), "'it''s'");
}

TEST(ChildProgram, TheRunPlotsLandInAFolderOfAnyName) {
  if (!gnuplot_available()) GTEST_SKIP() << "no gnuplot (Debian: gnuplot-nox)";
  TempDir dir;
  const fs::path out = dir.path() / kNastyName;
  fs::create_directories(out);
  {
    TrialsCsv csv((out / "trials.csv").string(), "circle");
    TrialResult r;
    r.mae_rad = 0.2;
    r.mae_aligned_rad = 0.19;
    csv.append(0, "position", r, 0);
    r.mae_rad = 0.1;
    csv.append(1, "position", r, 0);
  }
  std::string warning;
  const std::vector<std::string> pngs = make_plots(out.string(), {}, {}, {"s0", "s1", "e0", "e1", "w0", "w1"}, warning);
  EXPECT_EQ(warning, "");
  ASSERT_EQ(pngs.size(), 1u);
  EXPECT_GT(fs::file_size(out / "mae.png"), 0u);
  EXPECT_EQ(read_text(out / "plots.gp").find(kNastyName), std::string::npos);  // names relative to the folder
  EXPECT_FALSE(hacked(dir));
}

TEST(ChildProgram, TheExperimentsFiguresLandInAFolderOfAnyName) {
  if (!gnuplot_available()) GTEST_SKIP() << "no gnuplot (Debian: gnuplot-nox)";
  TempDir dir;
  const fs::path out = dir.path() / kNastyName;
  for (const char* stage : {"circle-cerebellar", "circle-factory"}) {
    fs::create_directories(out / stage);
    TrialsCsv csv((out / stage / "trials.csv").string(), "circle");
    TrialResult r;
    for (std::uint64_t t = 0; t < 3; ++t) {
      r.mae_rad = r.mae_aligned_rad = 0.1 / static_cast<double>(t + 1);
      r.mae_joint_rad.fill(r.mae_rad);  // the figure's y axis is logarithmic: no zeros
      csv.append(t, stage, r, 0);
    }
  }
  std::vector<std::string> warnings;
  const FigureContext c{out.string(), 1000, 0.002, &warnings};
  EXPECT_EQ(plot_learning(c, "circle"), "results/learning_circle.png");
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_GT(fs::file_size(out / "results" / "learning_circle.png"), 0u);
  EXPECT_FALSE(hacked(dir));
}

// The program end to end: a run whose --out is such a folder writes every plot.
TEST(ChildProgram, APurkinjeRunIntoAFolderOfAnyNameWritesItsPlots) {
  if (!gnuplot_available()) GTEST_SKIP() << "no gnuplot (Debian: gnuplot-nox)";
  TempDir dir;
  const fs::path out = dir.path() / kNastyName;
  testing::ChildProcess run(PURKINJE_PROGRAM,
                            {"run", "config/tasks/circle.yaml", "--controller", "position", "--trials", "1", "--out",
                             out.string()},
                            PURKINJE_SOURCE_DIR, (dir.path() / "run.log").string());
  ASSERT_EQ(run.wait_exit(120.0), 0) << read_text(dir.path() / "run.log");
  for (const char* png : {"mae.png", "joints_first.png", "joints_last.png", "ee_path.png"})
    EXPECT_GT(fs::file_size(out / png), 0u) << png;
  EXPECT_FALSE(fs::exists(out / "plots.log")) << read_text(out / "plots.log");  // kept only when gnuplot fails
  EXPECT_FALSE(hacked(dir));
}

}  // namespace
}  // namespace purkinje::app
