// The compliance sections' tables, checked against the stages' own trials.csv and forces.csv:
// for `experiment compliance --quick` (its report) and `experiment paper --quick` (its Compliance
// section). Every number recomputed here, independently of the program's.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "program_runner.hpp"

namespace purkinje::app::testing {

// Where the learnt cerebellum's MAE comes from: the stages where it learnt the circle and the eight.
struct LearntStages {
  std::string circle, eight;
};

// The stages' stem of a report label: position x1/4 -> position-x0.25, as the plan names them.
inline std::string compliance_stem_of(const std::string& label) {
  if (label == "cerebellar after learning") return "cerebellar-learnt";
  if (label == "cerebellar before learning") return "cerebellar-naive";
  if (label == "cerebellar after payload and band") return "cerebellar-loads";
  std::smatch m;
  if (!std::regex_match(label, m, std::regex(R"(position x1(/(\d+))?)"))) return label;
  char buf[64];
  std::snprintf(buf, sizeof buf, "position-x%g", m[2].matched ? 1.0 / std::stod(m[2]) : 1.0);
  return buf;
}

// Mean and sample sd of the last 20 % of a stage's trials (at least one).
inline std::array<double, 2> final_window(const std::filesystem::path& trials_csv, const std::string& column) {
  const std::vector<double> v = trials_column(trials_csv, column);
  const std::size_t n = v.size(), k = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.2 * n)));
  double mean = 0.0, sq = 0.0;
  for (std::size_t i = n - k; i < n; ++i) mean += v[i] / static_cast<double>(k);
  for (std::size_t i = n - k; i < n; ++i) sq += (v[i] - mean) * (v[i] - mean);
  return {mean, k > 1 ? std::sqrt(sq / static_cast<double>(k - 1)) : 0.0};
}

inline constexpr double kPrinted4 = 0.5e-4 + 1e-9;  // 4 decimals

// Rows: position x1, x1/32, factory, the learnt cerebellum (its learning stages' MAE) and the one
// after the payload and band (circle only, frozen on the bare circle: its eight is n/a).
inline void expect_frontier_table(const std::string& report, const std::filesystem::path& out,
                                  const LearntStages& learnt) {
  const std::string cell = R"(\s*(?:([0-9.]+) ± ([0-9.]+)|(n/a))\s*)";
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \| [0-9\-]+ \| [0-9\-]+ \|)" + cell + R"(\|)" + cell + R"(\|)" + cell +
                       R"(\|)" + cell + R"(\|$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(report)) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    const std::string label = m[1];
    std::size_t c = 2;
    for (const char* task : {"circle", "eight"}) {
      std::string stage = compliance_stem_of(label) + "-" + task;
      if (label == "cerebellar after learning") stage = std::string(task) == "circle" ? learnt.circle : learnt.eight;
      const bool none = label == "cerebellar after payload and band" && std::string(task) == "eight";
      for (const char* column : {"mae_rad", "mae_aligned_rad"}) {
        if (none) {
          EXPECT_TRUE(m[c + 2].matched) << line << ": the loads were learnt on the circle only";
        } else {
          ASSERT_TRUE(m[c].matched) << line << " " << task << " " << column;
          const auto want = final_window(out / stage / "trials.csv", column);
          EXPECT_NEAR(std::stod(m[c]), want[0], kPrinted4) << line << " " << task << " " << column;
          EXPECT_NEAR(std::stod(m[c + 1]), want[1], kPrinted4) << line << " " << task << " " << column;
        }
        c += 3;
      }
    }
  }
  EXPECT_EQ(rows, 5u);
}

inline double forces_at(const std::filesystem::path& csv, const std::string& column, double trial) {
  const std::vector<double> t = trials_column(csv, "trial"), v = trials_column(csv, column);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] == trial) return v.at(i);
  ADD_FAILURE() << csv << ": no trial " << trial;
  return NAN;
}

// Obstacle trial 1, person trial 3, guide trial 5 (the plan's ContactTrials); 1 or 2 decimals.
inline void expect_contact_table(const std::string& report, const std::filesystem::path& out) {
  const std::string n = R"(\s*([0-9.]+)(?: \((?:over|inside)\))?\s*)";
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \|)" + n + R"(\|)" + n + R"(\|)" + n + R"(\|)" + n + R"(\|\s*([0-9.\-]+)\s*\|)"
                       R"(\s*([0-9.\-]+)\s*\|)" + n + R"(\|$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(report)) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    const std::string key = compliance_stem_of(m[1]) + "-contact";
    const std::filesystem::path csv = out / key / "forces.csv";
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
  EXPECT_EQ(rows, 5u);  // position x1, x1/32, factory, the cerebellum after learning and after the loads
}

// Every controller has its stiffness rows, eigenvalues ascending.
inline void expect_stiffness_table(const std::string& report) {
  const std::regex row(R"(^\| ([a-z0-9/ ]+) \| 0 \| (-?[0-9]+) / (-?[0-9]+) / (-?[0-9]+) \|.*$)");
  std::size_t rows = 0;
  for (const std::string& line : lines_of(report)) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    EXPECT_LE(std::stod(m[2]), std::stod(m[3])) << line;
    EXPECT_LE(std::stod(m[3]), std::stod(m[4])) << line;
  }
  EXPECT_EQ(rows, 6u);  // position x1, x1/32, factory, the cerebellum before, after learning, after the loads
}

// The cerebellum after the loads learnt them from the circle's weights: its probes start from
// the loads' stage, which starts from the circle's, with the payload and the band in its task.
inline void expect_loads_learnt_from(const std::filesystem::path& out, const std::string& circle_stage) {
  const std::string loads = read_text(out / "learn-loads-cerebellar" / "task.yaml");
  EXPECT_NE(loads.find(circle_stage + "/controller_state.bin"), std::string::npos);
  EXPECT_NE(loads.find("type: payload"), std::string::npos);
  EXPECT_NE(loads.find("type: elastic_band"), std::string::npos);
  EXPECT_NE(read_text(out / "cerebellar-loads-track" / "task.yaml").find("learn-loads-cerebellar/controller_state.bin"),
            std::string::npos);
}

inline void expect_compliance_tables(const std::string& report, const std::filesystem::path& out,
                                     const LearntStages& learnt) {
  expect_frontier_table(report, out, learnt);
  expect_contact_table(report, out);
  expect_stiffness_table(report);
  expect_loads_learnt_from(out, learnt.circle);
}

}  // namespace purkinje::app::testing
