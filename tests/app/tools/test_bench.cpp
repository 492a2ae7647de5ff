// `purkinje bench cerebellum` and `purkinje bench loop` with --json: one JSON object holding the
// keys app/README.md lists, with numbers that are consistent with each other and with the network
// (no timing thresholds: speed lives in the bench output, not in tests).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::joined;
using purkinje::app::testing::TempDir;
using Result = purkinje::app::testing::ProgramResult;

// The number after `"key": `, searched from the key `section` when given; nullopt if absent
// or not a number.
std::optional<double> json_number(const std::string& json, const std::string& key, const std::string& section = "") {
  std::size_t from = 0;
  if (!section.empty()) {
    from = json.find("\"" + section + "\": {");
    if (from == std::string::npos) return std::nullopt;
  }
  const std::string pattern = "\"" + key + "\": ";
  const std::size_t at = json.find(pattern, from);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = json.c_str() + at + pattern.size();
  char* end = nullptr;
  const double x = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  return x;
}

// One object: starts with '{', ends with '}' (then a newline at most), braces balanced.
bool one_json_object(const std::string& text) {
  std::string s = text;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  if (s.empty() || s.front() != '{' || s.back() != '}') return false;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{') ++depth;
    else if (c == '}' && --depth == 0 && i + 1 != s.size()) return false;  // a second object
  }
  return depth == 0 && !in_string;
}

// The keys both benches share (app/README.md, "Commands"), and the relations they must hold.
void expect_shared_keys(const std::string& json) {
  for (const char* key : {"rt_factor", "tick_us_p50", "tick_us_p99", "tick_us_p999", "tick_us_max", "peak_rss_mb"})
    ASSERT_TRUE(json_number(json, key).has_value()) << key << " missing in " << json;
  const double rt = *json_number(json, "rt_factor");
  EXPECT_TRUE(std::isfinite(rt) && rt > 0.0) << json;
  const double p50 = *json_number(json, "tick_us_p50"), p99 = *json_number(json, "tick_us_p99");
  const double p999 = *json_number(json, "tick_us_p999"), max = *json_number(json, "tick_us_max");
  // A tick does work, so it takes CPU time; percentiles of one sample set are ordered.
  EXPECT_GT(p50, 0.0) << json;
  EXPECT_LE(p50, p99) << json;
  EXPECT_LE(p99, p999) << json;
  EXPECT_LE(p999, max) << json;
  // The full network holds 60,000 x 600 PF-PC weights: at 2 bytes each at least 69 MB resident.
  EXPECT_GT(*json_number(json, "peak_rss_mb"), 60000.0 * 600 * 2 / (1024.0 * 1024.0)) << json;
  for (const char* layer : {"mf", "gc", "pc", "dcn", "cf"})
    ASSERT_TRUE(json_number(json, layer, "spikes_per_s").has_value()) << "spikes_per_s." << layer << " in " << json;
  // One mossy fibre of each of the 4 subgroups of each of the 6 joints fires every 2 ms step.
  EXPECT_NEAR(*json_number(json, "mf", "spikes_per_s"), 6 * 4 / 0.002, 1e-6 * 12000) << json;
  // PCs and DCN fire spontaneously (paper: about 61 and 125 Hz); CFs fire at >= 1 Hz each.
  EXPECT_GT(*json_number(json, "pc", "spikes_per_s"), 0.0) << json;
  EXPECT_GT(*json_number(json, "dcn", "spikes_per_s"), 0.0) << json;
  EXPECT_GT(*json_number(json, "cf", "spikes_per_s"), 0.0) << json;
}

TEST(BenchProgram, CerebellumJsonHasEveryKeyWithConsistentNumbers) {
  TempDir dir;
  const Result r = purkinje::app::testing::run_program("bench cerebellum --seconds 0.2 --json", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  ASSERT_TRUE(one_json_object(r.out)) << r.out;
  expect_shared_keys(r.out);
  // 0.2 s at 2 ms per tick.
  EXPECT_EQ(json_number(r.out, "steps", "config"), 100.0) << r.out;
  EXPECT_EQ(json_number(r.out, "gc", "config"), 60000.0) << r.out;  // the paper's network
  EXPECT_EQ(json_number(r.out, "pc", "config"), 600.0) << r.out;
  // The worst tick (a CF burst in every micro-complex) is measured and not cheaper than nothing.
  ASSERT_TRUE(json_number(r.out, "tick_us_max", "worst_case").has_value()) << r.out;
  EXPECT_GT(*json_number(r.out, "tick_us_max", "worst_case"), 0.0) << r.out;
}

TEST(BenchProgram, LoopJsonHasEveryKeyAndTheSplitAddsUp) {
  TempDir dir;
  const Result r = purkinje::app::testing::run_program("bench loop --seconds 0.2 --json", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  ASSERT_TRUE(one_json_object(r.out)) << r.out;
  expect_shared_keys(r.out);
  EXPECT_EQ(json_number(r.out, "ticks", "config"), 100.0) << r.out;
  const auto rt = json_number(r.out, "rt_factor"), rt_ctl = json_number(r.out, "rt_factor_controller");
  const auto rt_arm = json_number(r.out, "rt_factor_arm"), share = json_number(r.out, "arm_share", "split_cpu_us");
  ASSERT_TRUE(rt && rt_ctl && rt_arm && share) << r.out;
  // The tick is the arm's part plus the controller's (plus the clock reads), so each part
  // alone runs at least as fast as the whole, and the arm's share is a fraction.
  EXPECT_GE(*rt_ctl, *rt) << r.out;
  EXPECT_GE(*rt_arm, *rt) << r.out;
  EXPECT_GT(*share, 0.0) << r.out;
  EXPECT_LT(*share, 1.0) << r.out;
}

TEST(BenchProgram, CerebellumRejectsAnUnknownEngineNamingTheOption) {
  TempDir dir;
  const Result r = purkinje::app::testing::run_program("bench cerebellum --engine gpu --seconds 0.2", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(joined(r.err_lines).find("--engine"), std::string::npos) << joined(r.err_lines);
}

}  // namespace
