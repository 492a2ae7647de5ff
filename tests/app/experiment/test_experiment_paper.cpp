// `purkinje experiment paper --quick` end to end: every stage runs as its own process, and the
// report's tables, its compliance section's included, hold exactly the numbers the stages' own
// trials.csv and forces.csv files give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "compliance_tables.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {
namespace {

namespace fs = std::filesystem;

struct Stat {
  double mean = 0.0, sd = 0.0;
};

// Mean and sample sd (n - 1) over rows [first, last), written independently of the program's.
Stat window_stat(const std::vector<double>& v, std::size_t first, std::size_t last) {
  Stat s;
  const double n = static_cast<double>(last - first);
  for (std::size_t i = first; i < last; ++i) s.mean += v.at(i) / n;
  double sq = 0.0;
  for (std::size_t i = first; i < last; ++i) sq += (v[i] - s.mean) * (v[i] - s.mean);
  s.sd = last - first > 1 ? std::sqrt(sq / (n - 1.0)) : 0.0;
  return s;
}

// The report prints 4 decimals: a number agrees when it rounds to the printed one.
constexpr double kPrinted = 0.5e-4 + 1e-9;

void expect_cell(const std::string& mean, const std::string& sd, const Stat& want, const std::string& where) {
  EXPECT_NEAR(std::stod(mean), want.mean, kPrinted) << where;
  EXPECT_NEAR(std::stod(sd), want.sd, kPrinted) << where;
}

void expect_stages_and_report(const fs::path& out) {
  ASSERT_TRUE(fs::exists(out / "RESULTS.md"));
  for (const char* stage : {"circle-cerebellar", "circle-factory", "circle-position", "eight-cerebellar",
                            "target_reaching-factory", "target_reaching-position",
                            "unstructured-cerebellar", "unseen-cerebellar", "delay-100ms-cerebellar"})
    EXPECT_TRUE(fs::exists(out / stage / "trials.csv")) << stage;
  // The unstructured stage starts from the circle's learnt weights, not from scratch.
  EXPECT_NE(read_text(out / "unstructured-cerebellar" / "task.yaml").find("circle-cerebellar/controller_state.bin"),
            std::string::npos);
  // The DCN raster came out of the plugin: each spike in the window of steps the task asked
  // for (one 1000-step trial from each start), every window with spikes.
  std::smatch m;
  const std::string task = read_text(out / "circle-cerebellar" / "task.yaml");
  ASSERT_TRUE(std::regex_search(task, m, std::regex(R"(dcn_raster_steps: \[(\d+), (\d+), (\d+)\])")));
  const std::vector<std::size_t> starts = {std::stoul(m[1]), std::stoul(m[2]), std::stoul(m[3])};
  const std::vector<std::string> rows = lines_of(read_text(out / "circle-cerebellar" / "dcn_raster.csv"));
  ASSERT_GT(rows.size(), 1u);
  EXPECT_EQ(rows[0], "window,step,dcn");
  std::vector<std::size_t> per_window(3, 0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::size_t w = 0, step = 0, dcn = 0;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%zu,%zu,%zu", &w, &step, &dcn), 3) << rows[i];
    ASSERT_LT(w, 3u) << rows[i];
    EXPECT_GE(step, starts[w]) << rows[i];
    EXPECT_LT(step, starts[w] + 1000) << rows[i];
    ++per_window[w];
  }
  for (std::size_t w = 0; w < 3; ++w) EXPECT_GT(per_window[w], 0u) << "window " << w;
}

void expect_learning_tables(const fs::path& out) {
  // | task | label (trials a-b) | cer aligned | cer same | paper | factory same | factory aligned | paper | position same |
  const std::string cell = R"(\s*([0-9.]+) ± ([0-9.]+)\s*)";
  const std::regex row(R"(^\| (circle|eight|target_reaching|unseen) \| (initial|middle|final) \(trials (\d+)-(\d+)\) \|)" +
                       cell + R"(\|)" + cell + R"(\|[^|]*\|)" + cell + R"(\|)" + cell + R"(\|[^|]*\|)" + cell +
                       R"(\|$)");
  std::size_t rows = 0;
  std::map<std::string, std::size_t> last_of;
  for (const std::string& line : lines_of(read_text(out / "RESULTS.md"))) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    const std::string task = m[1];
    const std::size_t first = std::stoul(m[3]), last = std::stoul(m[4]);
    ASSERT_LT(first, last) << line;
    if (m[2] == "initial") {
      EXPECT_EQ(first, 0u) << line;  // the paper's windows start at trial 0
    }
    if (m[2] == "final") last_of[task] = last;
    const fs::path cer = out / (task + "-cerebellar") / "trials.csv";
    const fs::path fac = out / (task + "-factory") / "trials.csv";
    const fs::path pos = out / (task + "-position") / "trials.csv";
    expect_cell(m[5], m[6], window_stat(trials_column(cer, "mae_aligned_rad"), first, last), line);
    expect_cell(m[7], m[8], window_stat(trials_column(cer, "mae_rad"), first, last), line);
    expect_cell(m[9], m[10], window_stat(trials_column(fac, "mae_rad"), first, last), line);
    expect_cell(m[11], m[12], window_stat(trials_column(fac, "mae_aligned_rad"), first, last), line);
    expect_cell(m[13], m[14], window_stat(trials_column(pos, "mae_rad"), first, last), line);
  }
  EXPECT_EQ(rows, 12u);  // 4 tasks x (initial, middle, final)
  // The final window ends at the stage's last trial, as the paper's 400-500 of 500 does.
  for (const auto& [task, last] : last_of)
    EXPECT_EQ(last, trials_column(out / (task + "-cerebellar") / "trials.csv", "trial").size()) << task;
}

void expect_sensitivity_table(const fs::path& out) {
  const std::regex sens_row(R"(^\| (stiffness [0-9.]+x|delay [0-9]+ ms) \| ([a-z0-9.\-_]+) \|\s*([0-9.]+) ± ([0-9.]+)\s*\|.*$)");
  const std::regex header(R"(trials per point; the final MAE is the mean ± sd of trials (\d+)-(\d+)\.)");
  const std::string text = read_text(out / "RESULTS.md");
  std::smatch h;
  ASSERT_TRUE(std::regex_search(text, h, header));
  const std::size_t first = std::stoul(h[1]), last = std::stoul(h[2]);
  std::size_t rows = 0;
  for (const std::string& line : lines_of(text)) {
    std::smatch m;
    if (!std::regex_match(line, m, sens_row)) continue;
    ++rows;
    expect_cell(m[3], m[4], window_stat(trials_column(out / m[2].str() / "trials.csv", "mae_aligned_rad"), first, last),
                line);
  }
  EXPECT_EQ(rows, 6u);  // stiffness 0.5x, 1x, 2x; delay 20, 50, 100 ms
}

// The peak contact force of the block phase, per controller, is the largest the sim reported
// in that phase's trials (forces.csv, one row per trial).
void expect_block_forces(const fs::path& out) {
  const std::string text = read_text(out / "RESULTS.md");
  std::smatch phase;
  ASSERT_TRUE(std::regex_search(text, phase, std::regex(R"(\| person in the path \(block\) \| (\d+)-(\d+) \|)")));
  const std::size_t first = std::stoul(phase[1]), last = std::stoul(phase[2]);
  for (const char* controller : {"cerebellar", "factory", "position"}) {
    std::smatch m;
    const std::regex row(std::string(R"(\| person in the path \(block\) \| )") + controller + R"( \| ([0-9.]+) \|)");
    ASSERT_TRUE(std::regex_search(text, m, row)) << controller;
    const std::vector<double> peak =
        trials_column(out / (std::string("unstructured-") + controller) / "forces.csv", "block_peak_n");
    ASSERT_GE(peak.size(), last) << controller;
    double want = 0.0;
    for (std::size_t i = first; i < last; ++i) want = std::max(want, peak[i]);
    EXPECT_GT(want, 0.0) << controller << ": the arm never touched the wall";
    EXPECT_NEAR(std::stod(m[1]), want, 0.05 + 1e-9) << controller;  // printed with 1 decimal
  }
}

// One run (about 40 s on a quiet 2-core machine) for all the checks.
TEST(ExperimentPaper, QuickRunsEveryStageAndItsTablesHoldTheStagesOwnNumbers) {
  TempDir dir;
  const fs::path out = dir.path() / "paper";
  const ProgramResult r = run_program("experiment paper --quick --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  expect_stages_and_report(out);
  expect_learning_tables(out);
  expect_sensitivity_table(out);
  expect_block_forces(out);
  // The compliance stage group: its section's tables, its learnt cerebellum the paper's.
  const std::string report = read_text(out / "RESULTS.md");
  const std::size_t section = report.find("\n## Compliance\n");
  ASSERT_NE(section, std::string::npos);
  expect_compliance_tables(report.substr(section), out, {"circle-cerebellar", "eight-cerebellar"});
  EXPECT_TRUE(fs::exists(out / "results" / "compliance_frontier.png"));
}

}  // namespace
}  // namespace purkinje::app::testing
