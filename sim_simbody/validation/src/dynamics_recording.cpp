#include "purkinje/sim/dynamics_recording.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace purkinje::sim {
namespace {

RecordingError recording_error(const std::string& path, std::size_t line, const std::string& what) {
  std::ostringstream out;
  out << path;
  if (line > 0) out << ":" << line;
  out << ": " << what;
  return RecordingError(out.str());
}

std::vector<std::string_view> split_fields(std::string_view line, bool comma_separated) {
  std::vector<std::string_view> fields;
  const auto is_separator = [comma_separated](char c) {
    return comma_separated ? c == ',' : (c == ' ' || c == '\t');
  };
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i < line.size() && !is_separator(line[i])) continue;
    const std::string_view field = trim(line.substr(start, i - start));
    // Runs of blanks are one separator; an empty comma field is kept (and rejected later).
    if (comma_separated || !field.empty()) fields.push_back(field);
    start = i + 1;
  }
  return fields;
}

std::optional<double> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::size_t find_column(const std::vector<std::string_view>& header, const std::string& name,
                        const std::string& path, const std::vector<std::string>& joints) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it != header.end()) return static_cast<std::size_t>(it - header.begin());
  std::string expected;
  for (const auto& j : joints) expected += (expected.empty() ? "" : " ") + j;
  throw recording_error(path, 1,
                        "missing column '" + name +
                            "' (expected header names ang_<joint>, vel_<joint>, torq_<joint> "
                            "for the arm's joints " + expected + ")");
}

double median(std::vector<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// A logger stamps each sample: its steps must be regular for finite differences to hold.
double period_from_times(const std::vector<double>& time_s, const std::vector<std::size_t>& lines,
                         const std::string& path, const std::string& column) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < time_s.size(); ++k) steps.push_back(time_s[k] - time_s[k - 1]);
  const double period_s = median(steps);
  if (!(period_s > 0.0))
    throw recording_error(path, 0, "column '" + column + "' does not increase (median step " +
                                       std::to_string(period_s) + " s)");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (std::abs(steps[k] - period_s) > 0.5 * period_s) {
      std::ostringstream what;
      what << "column '" << column << "': irregular sampling, step " << steps[k]
           << " s against a median of " << period_s
           << " s (expected every step within 50% of the median)";
      throw recording_error(path, lines[k + 1], what.str());
    }
  }
  return period_s;
}

// Rates loggers run at. Spaced at least 20% apart, so a 5% estimate picks one.
constexpr double kLoggingRates_hz[] = {1,   2,   5,   10,  20,   25,   30,   40,
                                       50,  60,  100, 125, 200,  250,  300,  400,
                                       500, 1000, 2000, 4000, 5000, 8000, 10000};

// Without stamps: q[k+1] - q[k-1] = 2 dt qdot[k] + O(dt^3), pooled over joints by least
// squares. Velocity noise biases it by about 1%, too much to round to a whole Hz, so the
// nearest common logging rate is taken.
void find_period_from_motion(DynamicsRecording& rec, std::size_t dof) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 1; k + 1 < rec.q.size(); ++k) {
    for (std::size_t j = 0; j < dof; ++j) {
      num += (rec.q[k + 1][j] - rec.q[k - 1][j]) * rec.qdot[k][j];
      den += 2.0 * rec.qdot[k][j] * rec.qdot[k][j];
    }
  }
  if (!(den > 0.0) || !(num > 0.0))
    throw recording_error(rec.path, 0,
                          "no time column (time, time_s or t) and the velocities do not match "
                          "the positions' motion, so the sample period cannot be found");
  const double estimate_s = num / den;
  double period_s = 1.0 / kLoggingRates_hz[0];
  for (const double rate_hz : kLoggingRates_hz)
    if (std::abs(estimate_s * rate_hz - 1.0) < std::abs(estimate_s / period_s - 1.0))
      period_s = 1.0 / rate_hz;
  if (std::abs(estimate_s - period_s) > 0.05 * period_s) {
    std::ostringstream what;
    what << "no time column (time, time_s or t); the positions and velocities give a sample "
            "period of " << estimate_s << " s, not within 5% of a common logging rate "
            "(nearest " << 1.0 / period_s << " Hz): add a time column";
    throw recording_error(rec.path, 0, what.str());
  }
  std::ostringstream source;
  source << "no time column: estimated " << estimate_s
         << " s from positions and velocities, taken as " << 1.0 / period_s << " Hz";
  rec.sample_period_s = period_s;
  rec.sample_period_source = source.str();
}

}  // namespace

DynamicsRecording read_arm_recording_csv(const std::string& path, const std::vector<std::string>& joint_names) {
  const std::size_t dof = joint_names.size();
  if (dof == 0 || dof > kMaxJoints)
    throw RecordingError("read_arm_recording_csv: expected 1 to " +
                                std::to_string(kMaxJoints) + " joint names, got " +
                                std::to_string(dof));
  std::ifstream file(path);
  if (!file) throw recording_error(path, 0, "cannot open the recording");

  DynamicsRecording rec;
  rec.path = path;
  rec.joints = joint_names;

  std::string header_line;
  if (!std::getline(file, header_line))
    throw recording_error(path, 1, "empty file (expected a header line)");
  if (!header_line.empty() && header_line.back() == '\r') header_line.pop_back();
  const bool comma_separated = header_line.find(',') != std::string::npos;
  const std::vector<std::string_view> header = split_fields(header_line, comma_separated);

  std::vector<std::size_t> ang_col(dof), vel_col(dof), torq_col(dof);
  for (std::size_t j = 0; j < dof; ++j) {
    ang_col[j] = find_column(header, "ang_" + joint_names[j], path, joint_names);
    vel_col[j] = find_column(header, "vel_" + joint_names[j], path, joint_names);
    torq_col[j] = find_column(header, "torq_" + joint_names[j], path, joint_names);
  }
  std::optional<std::size_t> time_col;
  for (const char* name : {"time", "time_s", "t"}) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it != header.end()) {
      time_col = static_cast<std::size_t>(it - header.begin());
      break;
    }
  }

  std::vector<double> time_s;
  std::string line;
  std::size_t line_number = 1;
  std::vector<std::size_t> sample_lines;
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t,") == std::string::npos) continue;
    sample_lines.push_back(line_number);
    const std::vector<std::string_view> fields = split_fields(line, comma_separated);
    if (fields.size() != header.size())
      throw recording_error(path, line_number,
                            "expected " + std::to_string(header.size()) +
                                " fields as in the header, found " + std::to_string(fields.size()));
    const auto value = [&](std::size_t col) {
      const std::optional<double> v = parse_number(fields[col]);
      const std::string where = "column " + std::to_string(col + 1) + " ('" +
                                std::string(header[col]) + "'): ";
      if (!v) throw recording_error(path, line_number,
                                    where + "'" + std::string(fields[col]) + "' is not a number");
      if (!std::isfinite(*v))
        throw recording_error(path, line_number,
                              where + "'" + std::string(fields[col]) +
                                  "' is not finite (expected a finite number)");
      return *v;
    };
    JointVector q{}, qdot{}, torque{};
    for (std::size_t j = 0; j < dof; ++j) {
      q[j] = value(ang_col[j]);
      qdot[j] = value(vel_col[j]);
      torque[j] = value(torq_col[j]);
    }
    if (time_col) time_s.push_back(value(*time_col));
    rec.q.push_back(q);
    rec.qdot.push_back(qdot);
    rec.torque.push_back(torque);
  }
  if (rec.q.size() < 3)
    throw recording_error(path, 0, "found " + std::to_string(rec.q.size()) +
                                       " samples, expected at least 3");

  if (time_col) {
    const std::string column(header[*time_col]);
    rec.sample_period_s = period_from_times(time_s, sample_lines, path, column);
    rec.sample_period_source = "median step of column '" + column + "'";
  } else {
    find_period_from_motion(rec, dof);
  }
  rec.lines = std::move(sample_lines);
  return rec;
}

DynamicsRecording read_recording_csv(const std::string& path,
                                     const std::vector<std::string>& joint_short_names) {
  std::vector<std::string> names;
  for (const std::string& j : joint_short_names) names.push_back("left_" + j);
  DynamicsRecording rec = read_arm_recording_csv(path, names);
  rec.joints = joint_short_names;
  return rec;
}

int estimate_velocity_lag_samples(const DynamicsRecording& rec, int max_lag) {
  const auto n = static_cast<std::ptrdiff_t>(rec.q.size());
  if (max_lag < 0 || n < 2 * max_lag + 3) return 0;
  const std::size_t dof = rec.joints.size();
  const double two_dt = 2.0 * rec.sample_period_s;
  // The same samples for every lag, so the errors compare.
  const auto mismatch = [&](int lag) {
    double error = 0.0;
    for (std::ptrdiff_t k = max_lag + 1; k + max_lag + 1 < n; ++k) {
      const JointVector& q_next = rec.q[static_cast<std::size_t>(k - lag + 1)];
      const JointVector& q_prev = rec.q[static_cast<std::size_t>(k - lag - 1)];
      const JointVector& qdot = rec.qdot[static_cast<std::size_t>(k)];
      for (std::size_t j = 0; j < dof; ++j) {
        const double e = (q_next[j] - q_prev[j]) / two_dt - qdot[j];
        error += e * e;
      }
    }
    return error;
  };
  int best_lag = 0;  // kept unless another lag is strictly better (a still arm: no shift)
  double best_error = mismatch(0);
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    const double error = mismatch(lag);
    if (error < best_error) {
      best_error = error;
      best_lag = lag;
    }
  }
  return best_lag;
}

}  // namespace purkinje::sim
