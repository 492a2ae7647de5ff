// Reading recordings in the real-Baxter dataset's layout, and the errors bad files get.
#include "purkinje/sim/dynamics_recording.hpp"
#include "purkinje/types/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace purkinje::sim {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kJoints = {"s0", "s1"};

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) /
          ("purkinje_recording_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string header(const char* sep, bool with_time) {
  std::ostringstream h;
  if (with_time) h << "time" << sep;
  const char* kinds[] = {"ang_left_", "vel_left_", "torq_left_"};
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t j = 0; j < kJoints.size(); ++j) h << (c + j > 0 ? sep : "") << kinds[c] << kJoints[j];
  return h.str();
}

// q = 0.3 sin(w t) on both joints at 100 Hz, velocity exact, torque a made-up column.
std::string recording_text(const char* sep, bool with_time, std::size_t samples,
                           const std::function<double(std::size_t)>& time_of = nullptr) {
  constexpr double kPeriod_s = 0.01, kW = 2.0 * std::numbers::pi * 0.5;
  std::ostringstream text;
  text.precision(17);
  text << header(sep, with_time) << "\n";
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = kPeriod_s * k;
    const double q = 0.3 * std::sin(kW * t), v = 0.3 * kW * std::cos(kW * t);
    if (with_time) text << (time_of ? time_of(k) : t) << sep;
    text << q << sep << -q << sep << v << sep << -v << sep << 1.0 + k << sep << 2.0 + k << "\n";
  }
  return text.str();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_recording_csv(path, kJoints);
  } catch (const purkinje::RecordingError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DynamicsRecording, ReadsTheDatasetLayoutAndFindsItsRateFromTheMotion) {
  const std::string path = write_file("blank.csv", recording_text(" ", false, 400));
  const DynamicsRecording rec = read_recording_csv(path, kJoints);
  EXPECT_EQ(rec.path, path);
  ASSERT_EQ(rec.q.size(), 400u);
  EXPECT_EQ(rec.joints, kJoints);
  // Central differences of the exact motion give dt sin(w dt)/(w dt): rounds to 100 Hz.
  EXPECT_DOUBLE_EQ(rec.sample_period_s, 0.01);
  EXPECT_THAT(rec.sample_period_source, HasSubstr("estimated"));
  EXPECT_DOUBLE_EQ(rec.q[10][0], 0.3 * std::sin(std::numbers::pi * 0.1));
  EXPECT_DOUBLE_EQ(rec.q[10][1], -rec.q[10][0]);
  EXPECT_DOUBLE_EQ(rec.torque[10][0], 11.0);
  EXPECT_DOUBLE_EQ(rec.torque[10][1], 12.0);
  std::remove(path.c_str());
}

TEST(DynamicsRecording, TakesTheMedianStepOfATimeColumn) {
  // Stamps at 250 Hz with one late sample: the median ignores it.
  const auto stamp = [](std::size_t k) { return 0.004 * k + (k == 50 ? 0.001 : 0.0); };
  const std::string path = write_file("timed.csv", recording_text(",", true, 100, stamp));
  const DynamicsRecording rec = read_recording_csv(path, kJoints);
  EXPECT_NEAR(rec.sample_period_s, 0.004, 1e-15);
  EXPECT_THAT(rec.sample_period_source, HasSubstr("'time'"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, IrregularTimeColumnIsAnErrorNamingTheLine) {
  // Sample 60 (file line 62: header, then samples from line 2) comes two periods late.
  const std::string path = write_file("gap.csv", recording_text(",", true, 100, [](std::size_t k) {
    return 0.01 * k + (k >= 60 ? 0.01 : 0.0);
  }));
  const std::string what = error_of(path);
  EXPECT_THAT(what, HasSubstr(path + ":62:"));
  EXPECT_THAT(what, HasSubstr("irregular"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, MissingColumnIsAnErrorNamingFileAndColumn) {
  std::string text = recording_text(" ", false, 50);
  text.replace(text.find("vel_left_s1"), 11, "vel_left_xx");
  const std::string path = write_file("missing.csv", text);
  const std::string what = error_of(path);
  EXPECT_THAT(what, HasSubstr(path + ":1:"));
  EXPECT_THAT(what, HasSubstr("missing column 'vel_left_s1'"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, NonNumberIsAnErrorNamingLineAndColumn) {
  // Third sample (line 4), first field: ang_left_s0.
  const std::string text = recording_text(" ", false, 2) + "x0.1 0.2 0 0 1 2\n";
  const std::string path = write_file("word.csv", text);
  const std::string what = error_of(path);
  EXPECT_THAT(what, HasSubstr(path + ":4:"));
  EXPECT_THAT(what, HasSubstr("column 1 ('ang_left_s0')"));
  EXPECT_THAT(what, HasSubstr("is not a number"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, NanIsAnError) {
  std::string text = recording_text(" ", false, 50);
  const std::size_t line2 = text.find('\n') + 1;
  text.replace(line2, text.find(' ', line2) - line2, "nan");
  const std::string path = write_file("nan.csv", text);
  const std::string what = error_of(path);
  EXPECT_THAT(what, HasSubstr(path + ":2:"));
  EXPECT_THAT(what, HasSubstr("not finite"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, ShortLineIsAnErrorNamingTheLine) {
  std::string text = recording_text(" ", false, 50);
  text += "0.1 0.2\n";
  const std::string path = write_file("short.csv", text);
  const std::string what = error_of(path);
  EXPECT_THAT(what, HasSubstr(path + ":52:"));
  EXPECT_THAT(what, HasSubstr("expected 6 fields"));
  std::remove(path.c_str());
}

TEST(DynamicsRecording, StillArmWithoutTimeColumnHasNoPeriod) {
  std::string text = header(" ", false) + "\n";
  for (int k = 0; k < 20; ++k) text += "0.1 0.2 0 0 1 2\n";
  const std::string path = write_file("still.csv", text);
  EXPECT_THAT(error_of(path), HasSubstr("sample period cannot be found"));
  std::remove(path.c_str());
}

TEST(VelocityLag, FindsTheShiftOfADelayedVelocity) {
  // qdot[k] = exact velocity at sample k - 2, as a logger two samples late would write it.
  constexpr double kPeriod_s = 0.01, kW = 2.0 * std::numbers::pi * 0.7;
  DynamicsRecording rec;
  rec.joints = kJoints;
  rec.sample_period_s = kPeriod_s;
  for (std::size_t k = 0; k < 300; ++k) {
    const double t = kPeriod_s * k, late = t - 2.0 * kPeriod_s;
    rec.q.push_back({0.3 * std::sin(kW * t), 0.2 * std::cos(kW * t)});
    rec.qdot.push_back({0.3 * kW * std::cos(kW * late), -0.2 * kW * std::sin(kW * late)});
  }
  EXPECT_EQ(estimate_velocity_lag_samples(rec), 2);
  for (auto& q : rec.q) q = JointVector{};
  for (auto& v : rec.qdot) v = JointVector{};
  EXPECT_EQ(estimate_velocity_lag_samples(rec), 0);  // a still arm gives no reason to shift
}

TEST(DynamicsRecording, MissingFileIsAnError) {
  EXPECT_THAT(error_of(temp_path("does_not_exist.csv")), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace purkinje::sim
