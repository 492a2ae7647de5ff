#include "trajectory.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "config_error.hpp"

namespace purkinje::app {

std::vector<JointVector> load_joint_samples(const std::string& path, std::size_t columns, std::size_t min_samples) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the trajectory file (expected a readable text file)");
  std::vector<JointVector> rows;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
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
                        " columns (s0 s1 e0 e1 w0 w1 w2), got " + std::to_string(n));
    rows.push_back(row);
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
                           double sample_period_s, std::size_t samples_per_segment, std::size_t segments) {
  const std::size_t needed = samples_per_segment * segments;
  std::vector<JointVector> q = load_joint_samples(position_path, kArmDof, needed);
  q.resize(needed);  // extra lines past the last segment are not part of the task
  std::vector<JointVector> qd;
  if (velocity_path.empty()) {
    qd = differentiate(q, samples_per_segment, sample_period_s, kArmDof);
  } else {
    qd = load_joint_samples(velocity_path, kArmDof, needed);
    qd.resize(needed);
  }
  const std::vector<JointVector> qdd = differentiate(qd, samples_per_segment, sample_period_s, kArmDof);

  Trajectory t;
  t.dof = kArmDof;
  t.sample_period_s = sample_period_s;
  t.samples_per_segment = samples_per_segment;
  t.samples.resize(needed);
  for (std::size_t i = 0; i < needed; ++i) {
    t.samples[i].dof = kArmDof;
    t.samples[i].position_rad = q[i];
    t.samples[i].velocity_rad_s = qd[i];
    t.samples[i].acceleration_rad_s2 = qdd[i];
  }
  return t;
}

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
