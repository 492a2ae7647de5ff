#include "trial/trajectory.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include "config/task_config.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/regular_file.hpp"
#ifdef PURKINJE_WITH_SIM
#include "purkinje/sim/urdf_chain.hpp"
#endif

namespace purkinje::app {

std::vector<JointVector> load_joint_samples(const std::string& path, std::size_t columns, std::size_t min_samples,
                                            std::vector<std::size_t>* line_numbers, std::size_t max_samples) {
  if (const std::string what = not_a_regular_file(path); !what.empty() && what != "missing")
    throw ConfigError(path + ": expected a regular text file of samples, got " + what);
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the trajectory file (expected a readable text file)");
  std::vector<JointVector> rows;
  std::string line;
  std::size_t line_no = 0;
  // The task's samples and no more (lines past the last segment are not part of it), each line
  // bounded: a file of 10^7 lines, or one line without end, is never held whole.
  while (rows.size() < max_samples && std::getline(in, line)) {
    ++line_no;
    if (line.size() > kMaxSampleLineBytes)
      throw ConfigError(path + ":" + std::to_string(line_no) + ": a line of " + std::to_string(line.size()) +
                        " bytes, expected at most " + std::to_string(kMaxSampleLineBytes) + " (one sample: " +
                        std::to_string(columns) + " numbers)");
    std::istringstream words(line);
    std::string word;
    JointVector row{};
    std::size_t n = 0;
    while (words >> word) {
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(word.c_str(), &end);
      if (end != word.c_str() + word.size() || errno == ERANGE)
        throw ConfigError(path + ":" + std::to_string(line_no) + ": column " + std::to_string(n + 1) +
                          ": expected a number, got '" + word + "'");
      if (!std::isfinite(x))
        throw ConfigError(path + ":" + std::to_string(line_no) + ": column " + std::to_string(n + 1) +
                          ": expected a finite number, got '" + word + "'");
      if (n < kMaxJoints) row[n] = x;
      ++n;
    }
    if (n == 0) continue;
    if (n != columns)
      throw ConfigError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(columns) +
                        " columns (one per joint of the task's arm), got " + std::to_string(n));
    rows.push_back(row);
    if (line_numbers != nullptr) line_numbers->push_back(line_no);
  }
  if (rows.size() < min_samples)
    throw ConfigError(path + ": expected at least " + std::to_string(min_samples) + " samples (lines), got " +
                      std::to_string(rows.size()));
  return rows;
}

std::vector<JointVector> differentiate(const std::vector<JointVector>& x, std::size_t segment_length,
                                       double period_s, std::size_t dof) {
  std::vector<JointVector> d(x.size(), JointVector{});
  if (segment_length < 2) return d;
  for (std::size_t start = 0; start + segment_length <= x.size(); start += segment_length) {
    for (std::size_t k = 0; k < segment_length; ++k) {
      const std::size_t i = start + k;
      const std::size_t lo = k == 0 ? i : i - 1;
      const std::size_t hi = k + 1 == segment_length ? i : i + 1;
      for (std::size_t j = 0; j < dof; ++j)
        d[i][j] = (x[hi][j] - x[lo][j]) / (static_cast<double>(hi - lo) * period_s);
    }
  }
  return d;
}

Trajectory make_trajectory(const std::string& position_path, const std::string& velocity_path,
                           double sample_period_s, std::size_t samples_per_segment, std::size_t segments,
                           std::size_t dof) {
  if (dof == 0 || dof > kMaxJoints)
    throw ConfigError(position_path + ": expected an arm of 1.." + std::to_string(kMaxJoints) + " joints, got " +
                      std::to_string(dof));
  const std::size_t needed = samples_per_segment * segments;
  std::vector<std::size_t> lines;
  std::vector<JointVector> q = load_joint_samples(position_path, dof, needed, &lines, needed);
  q.resize(needed);  // extra lines past the last segment are not part of the task
  lines.resize(needed);
  std::vector<JointVector> qd;
  if (velocity_path.empty()) {
    qd = differentiate(q, samples_per_segment, sample_period_s, dof);
  } else {
    qd = load_joint_samples(velocity_path, dof, needed, nullptr, needed);
    qd.resize(needed);
  }
  const std::vector<JointVector> qdd = differentiate(qd, samples_per_segment, sample_period_s, dof);

  Trajectory t;
  t.dof = dof;
  t.sample_period_s = sample_period_s;
  t.samples_per_segment = samples_per_segment;
  t.position_line = std::move(lines);
  t.samples.resize(needed);
  for (std::size_t i = 0; i < needed; ++i) {
    t.samples[i].dof = dof;
    t.samples[i].position_rad = q[i];
    t.samples[i].velocity_rad_s = qd[i];
    t.samples[i].acceleration_rad_s2 = qdd[i];
  }
  return t;
}

namespace {

std::string format_speed(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x << " rad/s";
  return s.str();
}

std::string format_number(double x) {
  std::ostringstream s;
  s << x;  // 6 significant digits
  return s.str();
}

// The sample's line in the position file.
std::string line_of(const Trajectory& trajectory, std::size_t i) {
  return i < trajectory.position_line.size() ? std::to_string(trajectory.position_line[i])
                                             : "sample " + std::to_string(i + 1);
}

}  // namespace

void check_velocity_limits(const Trajectory& trajectory, const std::string& position_path,
                           const std::vector<std::string>& joint_names,
                           const std::vector<double>& velocity_limit_rad_s) {
  const std::size_t n = trajectory.samples_per_segment;
  const std::size_t joints = std::min({trajectory.dof, joint_names.size(), velocity_limit_rad_s.size()});
  for (std::size_t i = 1; n > 1 && i < trajectory.samples.size(); ++i) {
    if (i % n == 0) continue;  // a segment boundary is a new movement, approached separately
    const JointVector& a = trajectory.samples[i - 1].position_rad;
    const JointVector& b = trajectory.samples[i].position_rad;
    for (std::size_t j = 0; j < joints; ++j) {
      const double limit = velocity_limit_rad_s[j];
      if (!(limit > 0.0)) continue;
      const double speed = std::abs(b[j] - a[j]) / trajectory.sample_period_s;
      if (speed <= kVelocityLimitRejectRatio * limit) continue;
      std::ostringstream ratio;
      ratio << kVelocityLimitRejectRatio;
      throw ConfigError(position_path + ":" + line_of(trajectory, i) + ": " + joint_names[j] + " steps at " + format_speed(speed) +
                        " from the sample before, expected at most " +
                        format_speed(kVelocityLimitRejectRatio * limit) + " (" + ratio.str() +
                        " x the URDF's <limit velocity> " + format_speed(limit) + ")");
    }
  }
}

void check_position_limits(const Trajectory& trajectory, const std::string& position_path,
                           const std::vector<std::string>& joint_names, const std::vector<double>& lower_rad,
                           const std::vector<double>& upper_rad) {
  const std::size_t joints = std::min({trajectory.dof, joint_names.size(), lower_rad.size(), upper_rad.size()});
  const double m = kPositionLimitMarginRad;
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const JointVector& q = trajectory.samples[i].position_rad;
    for (std::size_t j = 0; j < joints; ++j) {
      const bool low = q[j] < lower_rad[j] + m;
      if (!low && q[j] <= upper_rad[j] - m) continue;
      const std::string bound = low ? "at least " + format_number(lower_rad[j] + m) : "at most " + format_number(upper_rad[j] - m);
      throw ConfigError(position_path + ":" + line_of(trajectory, i) + ": " + joint_names[j] + " = " +
                        format_number(q[j]) + " rad, expected " + bound + " rad (the URDF's <limit " +
                        (low ? "lower> " + format_number(lower_rad[j]) : "upper> " + format_number(upper_rad[j])) +
                        " rad " + (low ? "plus" : "less") + " a " + format_number(m) + " rad margin)");
    }
  }
}

namespace {

// The task's URDF <limit> per joint, in the task's joint order; empty without the simulator.
struct UrdfLimits {
  std::vector<double> velocity_rad_s, lower_rad, upper_rad;
};

UrdfLimits urdf_limits(const TaskConfig& task) {
  UrdfLimits limits;
#ifdef PURKINJE_WITH_SIM
  try {
    for (const sim::ChainJoint& j : sim::load_urdf_chain(task.arm.urdf_path, task.arm.base_link, task.arm.joints).joints) {
      limits.velocity_rad_s.push_back(j.velocity_rad_s);
      limits.lower_rad.push_back(j.lower_rad);
      limits.upper_rad.push_back(j.upper_rad);
    }
  } catch (const UrdfError& e) {
    throw ConfigError(task.arm_file + ": " + e.what());
  }
#else
  (void)task;
#endif
  return limits;
}

}  // namespace

void check_joint_limits(const Trajectory& trajectory, const TaskConfig& task) {
  const UrdfLimits limits = urdf_limits(task);
  check_velocity_limits(trajectory, task.position_path, task.arm.joints, limits.velocity_rad_s);
  check_position_limits(trajectory, task.position_path, task.arm.joints, limits.lower_rad, limits.upper_rad);
}

std::vector<double> velocity_limits_rad_s(const TaskConfig& task) { return urdf_limits(task).velocity_rad_s; }

ReferenceEnvelope reference_envelope(const Trajectory& trajectory) {
  ReferenceEnvelope e;
  if (trajectory.samples.empty()) return e;
  e.position_min_rad = e.position_max_rad = trajectory.samples.front().position_rad;
  e.velocity_min_rad_s = e.velocity_max_rad_s = trajectory.samples.front().velocity_rad_s;
  for (const JointReference& s : trajectory.samples) {
    for (std::size_t j = 0; j < trajectory.dof; ++j) {
      e.position_min_rad[j] = std::min(e.position_min_rad[j], s.position_rad[j]);
      e.position_max_rad[j] = std::max(e.position_max_rad[j], s.position_rad[j]);
      e.velocity_min_rad_s[j] = std::min(e.velocity_min_rad_s[j], s.velocity_rad_s[j]);
      e.velocity_max_rad_s[j] = std::max(e.velocity_max_rad_s[j], s.velocity_rad_s[j]);
    }
  }
  return e;
}

}  // namespace purkinje::app
