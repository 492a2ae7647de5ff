// `purkinje experiment compliance --quick` end to end: every stage runs as its own process, and the
// report's frontier and contact tables hold exactly the numbers the stages' own trials.csv and
// forces.csv give; the obstacle's contact starts no earlier than the wall appears.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {
namespace {

namespace fs = std::filesystem;

// The stages' stem of a report label: position x1/4 -> position-x0.25, as the plan names them.
std::string stem_of(const std::string& label) {
  if (label == "cerebellar after learning") return "cerebellar-learnt";
  if (label == "cerebellar before learning") return "cerebellar-naive";
  std::smatch m;
  if (!std::regex_match(label, m, std::regex(R"(position x1(/(\d+))?)"))) return label;
  char buf[64];
  std::snprintf(buf, sizeof buf, "position-x%g", m[2].matched ? 1.0 / std::stod(m[2]) : 1.0);
  return buf;
}

// The stage a label's MAE comes from: the learnt cerebellum's is its learning stage.
std::string mae_stage(const std::string& label, const std::string& task) {
  if (label == "cerebellar after learning") return "learn-" + task + "-cerebellar";
  return stem_of(label) + "-" + task;
}

// Mean and sample sd of the last 20 % of a stage's trials (at least one), written independently.
std::array<double, 2> final_window(const fs::path& trials_csv, const std::string& column) {
  const std::vector<double> v = trials_column(trials_csv, column);
  const std::size_t n = v.size(), k = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.2 * n)));
  double mean = 0.0, sq = 0.0;
  for (std::size_t i = n - k; i < n; ++i) mean += v[i] / static_cast<double>(k);
  for (std::size_t i = n - k; i < n; ++i) sq += (v[i] - mean) * (v[i] - mean);
  return {mean, k > 1 ? std::sqrt(sq / static_cast<double>(k - 1)) : 0.0};
}

constexpr double kPrinted4 = 0.5e-4 + 1e-9;  // 4 decimals

void expect_frontier_table(const fs::path& out) {
  const std::string cell = R"(\s*([0-9.]+) ± ([0-9.]+)\s*)";
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \| [0-9\-]+ \| [0-9\-]+ \|)" + cell + R"(\|)" + cell + R"(\|)" + cell +
                       R"(\|)" + cell + R"(\|$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(read_text(out / "RESULTS.md"))) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    const std::string label = m[1];
    std::size_t c = 2;
    for (const char* task : {"circle", "eight"})
      for (const char* column : {"mae_rad", "mae_aligned_rad"}) {
        const auto want = final_window(out / mae_stage(label, task) / "trials.csv", column);
        EXPECT_NEAR(std::stod(m[c]), want[0], kPrinted4) << line << " " << task << " " << column;
        EXPECT_NEAR(std::stod(m[c + 1]), want[1], kPrinted4) << line << " " << task << " " << column;
        c += 2;
      }
  }
  EXPECT_EQ(rows, 4u);  // position x1, x1/32, factory, the learnt cerebellum
}

double forces_at(const fs::path& csv, const std::string& column, double trial) {
  const std::vector<double> t = trials_column(csv, "trial"), v = trials_column(csv, column);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] == trial) return v.at(i);
  ADD_FAILURE() << csv << ": no trial " << trial;
  return NAN;
}

// Obstacle trial 1, person trial 3, guide trial 5 (the plan's ContactTrials); 1 or 2 decimals.
void expect_contact_table(const fs::path& out) {
  const std::string n = R"(\s*([0-9.]+)(?: \((?:over|inside)\))?\s*)";
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \|)" + n + R"(\|)" + n + R"(\|)" + n + R"(\|)" + n + R"(\|\s*([0-9.\-]+)\s*\|)"
                       R"(\s*([0-9.\-]+)\s*\|)" + n + R"(\|$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(read_text(out / "RESULTS.md"))) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    const std::string key = stem_of(m[1]) + "-contact";
    const fs::path csv = out / key / "forces.csv";
    EXPECT_NEAR(std::stod(m[2]), forces_at(csv, "block_transient_peak_n", 1), 0.05 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[3]), forces_at(csv, "block_quasi_static_n", 1), 0.05 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[4]), forces_at(csv, "block_transient_peak_n", 3), 0.05 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[5]), forces_at(csv, "block_quasi_static_n", 3), 0.05 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[6]), forces_at(csv, "guide_person_work_j", 5), 0.005 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[7]), forces_at(csv, "guide_arm_work_j", 5), 0.005 + 1e-9) << line;
    EXPECT_NEAR(std::stod(m[8]), forces_at(csv, "guide_peak_n", 5), 0.05 + 1e-9) << line;
    // The wall appears at start_s (task.yaml): no contact before it.
    std::smatch s;
    const std::string task = read_text(out / key / "task.yaml");
    ASSERT_TRUE(std::regex_search(task, s, std::regex(R"(stiffness_n_per_m: 100000, damping_ns_per_m: 50, start_s: ([0-9.]+))")));
    EXPECT_GE(forces_at(csv, "block_onset_s", 1), std::stod(s[1])) << key;
  }
  EXPECT_EQ(rows, 4u);
}

// Every controller has its stiffness rows, eigenvalues ascending.
void expect_stiffness_table(const fs::path& out) {
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \| 0 \| (-?[0-9]+) / (-?[0-9]+) / (-?[0-9]+) \|.*$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(read_text(out / "RESULTS.md"))) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    EXPECT_LE(std::stod(m[2]), std::stod(m[3])) << line;
    EXPECT_LE(std::stod(m[3]), std::stod(m[4])) << line;
  }
  EXPECT_EQ(rows, 5u);  // position x1, x1/32, factory, the cerebellum before and after learning
}

// One run (about 100 s on a loaded 2-core machine) for all the checks.
TEST(ExperimentCompliance, QuickRunsEveryStageAndItsTablesHoldTheStagesOwnNumbers) {
  TempDir dir;
  const fs::path out = dir.path() / "compliance";
  const ProgramResult r = run_program("experiment compliance --quick --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  ASSERT_TRUE(fs::exists(out / "RESULTS.md"));
  EXPECT_TRUE(fs::exists(out / "results" / "compliance_frontier.png"));
  expect_frontier_table(out);
  expect_contact_table(out);
  expect_stiffness_table(out);
}

}  // namespace
}  // namespace purkinje::app::testing
