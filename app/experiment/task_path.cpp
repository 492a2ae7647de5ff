#include "experiment/task_path.hpp"

#include <algorithm>
#include <cmath>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

TaskPath::TaskPath(const TaskConfig& task)
    : task_(task),
      trajectory_(make_trajectory(task.position_path, task.velocity_path, task.sample_period_s, task.samples_per_trial,
                                  task.segments, task.arm.joints.size())),
      fk_(make_forward_kinematics(task.arm)) {
  if (!fk_) throw NoSimulatorError("this build has no simulator: the experiment places its probes by the arm's kinematics");
  for (std::size_t k = 0; k < task.samples_per_trial; ++k) {
    const auto p = fk_(trajectory_.sample(0, k).position_rad);
    for (int i = 0; i < 3; ++i) centre_[i] += p[i] / static_cast<double>(task.samples_per_trial);
  }
}

std::size_t TaskPath::sample_at(double t_s) const {
  return std::min(task_.samples_per_trial - 1, static_cast<std::size_t>(std::lround(t_s / task_.sample_period_s)));
}

std::array<double, 3> TaskPath::velocity_m_s(double t_s) const {
  const std::size_t n = task_.samples_per_trial, k = sample_at(t_s);
  const auto ahead = fk_(trajectory_.sample(0, (k + 1) % n).position_rad);
  const auto behind = fk_(trajectory_.sample(0, (k + n - 1) % n).position_rad);
  std::array<double, 3> v{};
  for (int i = 0; i < 3; ++i) v[i] = (ahead[i] - behind[i]) / (2.0 * task_.sample_period_s);
  return v;
}

double TaskPath::fastest_time_s(double from_s, double to_s) const {
  double best_s = from_s, best = -1.0;
  for (std::size_t k = 0; k < task_.samples_per_trial; ++k) {
    const double t_s = static_cast<double>(k) * task_.sample_period_s;
    if (t_s < from_s || t_s >= to_s) continue;
    const auto v = velocity_m_s(t_s);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > best) best = speed, best_s = t_s;
  }
  return best_s;
}

std::array<double, 3> TaskPath::outward(double t_s, double length) const {
  const auto p = at(t_s);
  const double dx = p[0] - centre_[0], dy = p[1] - centre_[1], r = std::hypot(dx, dy);
  std::array<double, 3> u{dx / r, dy / r, 0.0};
  for (double& x : u) x *= length;
  return u;
}

}  // namespace purkinje::app
