#include "arm/trajectory_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "arm/inverse_kinematics.hpp"
#include "config/arm_config_file.hpp"
#include "config/exit_code.hpp"
#include "config/number_text.hpp"
#include "config/task_config.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;

std::string number(double x) { return number_text(x); }

std::vector<double> start_pose(const TrajectoryOptions& o, const sim::Chain& chain) {
  if (o.start_rad.empty()) {
    std::vector<double> middle;
    for (const sim::ChainJoint& j : chain.joints) middle.push_back(0.5 * (j.lower_rad + j.upper_rad));
    return middle;
  }
  if (o.start_rad.size() != chain.joints.size())
    throw ConfigError("--start: expected " + std::to_string(chain.joints.size()) + " joint positions (rad), got " +
                      std::to_string(o.start_rad.size()));
  for (std::size_t j = 0; j < chain.joints.size(); ++j) {
    const sim::ChainJoint& cj = chain.joints[j];
    if (!(o.start_rad[j] >= cj.lower_rad + kPositionLimitMarginRad && o.start_rad[j] <= cj.upper_rad - kPositionLimitMarginRad))
      throw ConfigError("--start: " + cj.name + " at " + number(o.start_rad[j]) + " rad, expected within [" +
                        number(cj.lower_rad + kPositionLimitMarginRad) + ", " + number(cj.upper_rad - kPositionLimitMarginRad) +
                        "] (the URDF's limits less the run's 0.1 rad margin)");
  }
  return o.start_rad;
}

// Central differences inside a segment, one-sided at its ends: the run's own rule (differentiate).
std::vector<std::vector<double>> velocities(const std::vector<std::vector<double>>& q, std::size_t per_segment,
                                            double period_s) {
  const std::size_t dof = q.front().size();
  std::vector<JointVector> packed(q.size());
  for (std::size_t k = 0; k < q.size(); ++k)
    for (std::size_t j = 0; j < dof; ++j) packed[k][j] = q[k][j];
  const std::vector<JointVector> qd = differentiate(packed, per_segment, period_s, dof);
  std::vector<std::vector<double>> out(q.size(), std::vector<double>(dof));
  for (std::size_t k = 0; k < q.size(); ++k)
    for (std::size_t j = 0; j < dof; ++j) out[k][j] = qd[k][j];
  return out;
}

void check_path(const JointPath& p, const sim::Chain& chain, double period_s) {
  const std::size_t per = p.cartesian.samples_per_segment;
  for (std::size_t k = 0; k < p.position_rad.size(); ++k)
    for (std::size_t j = 0; j < chain.joints.size(); ++j) {
      const sim::ChainJoint& cj = chain.joints[j];
      const double q = p.position_rad[k][j];
      if (q < cj.lower_rad + kPositionLimitMarginRad - 1e-12 || q > cj.upper_rad - kPositionLimitMarginRad + 1e-12)
        throw ConfigError("joint limits: sample " + std::to_string(k) + ", joint " + cj.name + ": " + number(q) +
                          " rad, expected within the URDF's [" + number(cj.lower_rad) + ", " + number(cj.upper_rad) +
                          "] less the run's 0.1 rad margin");
      if (k % per == 0) continue;
      const double speed = std::abs(q - p.position_rad[k - 1][j]) / period_s;
      const double bound = kVelocityLimitRejectRatio * cj.velocity_rad_s;
      if (speed > bound)
        throw ConfigError("velocity limit: sample " + std::to_string(k) + ", joint " + cj.name + ": " + number(speed) +
                          " rad/s, expected at most " + number(bound) + " (1.5 x the URDF's " +
                          number(cj.velocity_rad_s) + " rad/s, as the run's reader enforces)");
    }
}

void write_rows(const fs::path& file, const std::vector<std::vector<double>>& rows) {
  std::ofstream out(file, std::ios::trunc);
  for (const auto& row : rows) {
    for (std::size_t j = 0; j < row.size(); ++j) out << (j ? " " : "") << number(row[j]);
    out << "\n";
  }
  if (!out.flush()) throw ResourceError(file.string() + ": cannot write");
}

std::string task_yaml(const TrajectoryOptions& o, const JointPath& p, const fs::path& out_dir) {
  const fs::path arm = fs::absolute(o.arm_path).lexically_normal();
  const fs::path relative = arm.lexically_relative(fs::absolute(out_dir).lexically_normal());
  const bool reaching = o.path.shape == PathShape::kTargets;
  std::ostringstream y;
  y << "# The paper's " << o.shape << " for this arm, written by `purkinje trajectory`: the hand's path\n"
    << "# (" << o.shape << "_xyz.txt, base frame) in joint space by inverse kinematics, the hand's orientation held.\n"
    << "# Paths are relative to this file's folder.\n"
    << "name: " << o.shape << "\n"
    << "arm: " << (relative.empty() ? arm.string() : relative.string()) << "\n"
    << "trajectory:\n"
    << "  position: " << o.shape << "_position.txt\n"
    << "  velocity: " << o.shape << "_velocity.txt\n"
    << "  sample_period_s: " << number(o.path.sample_period_s) << "\n"
    << "  samples_per_trial: " << p.cartesian.samples_per_segment << "\n"
    << "trials:\n"
    << "  count: " << (reaching ? 1000 : 500) << "          # the paper's\n"
    << "  order: " << (reaching ? "random_segment" : "sequential") << "\n";
  if (reaching) y << "  segments: " << p.cartesian.segments << "         # one reach per target, back to back\n";
  y << "seed: 1234\n"
    << "metrics:\n"
    << "  aligned_delay_s: 0.05   # the paper's cerebellar MAE: actual vs desired one efferent delay earlier\n"
    << "perturbations: []\n"
    << "controller: position\n"
    << "controllers:\n"
    << "  position: {}\n"
    << "  hold: {}\n";
  return y.str();
}

}  // namespace

JointPath plan_joint_path(const TrajectoryOptions& o) {
  const sim::ArmConfig arm = load_arm_config(o.arm_path);
  const ChainKinematics kinematics(sim::load_urdf_chain(arm.urdf_path, arm.base_link, arm.joints));
  const std::vector<double> start = start_pose(o, kinematics.chain());
  PathSpec spec = o.path;
  if (spec.shape == PathShape::kTargets) spec.targets_m = load_targets(o.targets_path);
  spec.start_hand_m = kinematics.pose(start).position_m;
  JointPath p;
  p.cartesian = make_cartesian_path(spec);
  IkOptions ik_options;
  ik_options.hold_orientation = kinematics.dof() >= 6;
  ik_options.limit_margin_rad = kPositionLimitMarginRad;
  const InverseKinematics ik(kinematics, start, ik_options);
  IkTarget target;
  target.rotation = kinematics.pose(start).rotation;  // the hand keeps the start pose's orientation
  std::vector<double> q = start, segment_start;
  for (std::size_t k = 0; k < p.cartesian.points_m.size(); ++k) {
    target.position_m = p.cartesian.points_m[k];
    // Each segment (a reach) starts where the first did, at the centre: the same solution.
    if (k > 0 && k % p.cartesian.samples_per_segment == 0) {
      q = segment_start;
      p.position_rad.push_back(q);
      continue;
    }
    IkResult r = ik.solve(target, q);
    if (k == 0) {  // from the start pose to the path's first point: as many solves as it takes
      for (int i = 0; i < 50 && r.position_error_m > 1e-9; ++i) r = ik.solve(target, r.q_rad);
    }
    if (r.position_error_m > kIkToleranceM)
      throw ConfigError("inverse kinematics: sample " + std::to_string(k) + ": the hand stays " +
                        number(r.position_error_m * 1e3) + " mm from the path, expected below " +
                        number(kIkToleranceM * 1e3) + " mm (a point out of reach, or a joint held at its limit)");
    q = r.q_rad;
    if (k == 0) segment_start = q;
    p.worst_position_error_m = std::max(p.worst_position_error_m, r.position_error_m);
    p.worst_orientation_error_rad = std::max(p.worst_orientation_error_rad, r.orientation_error_rad);
    p.position_rad.push_back(q);
  }
  p.velocity_rad_s = velocities(p.position_rad, p.cartesian.samples_per_segment, spec.sample_period_s);
  check_path(p, kinematics.chain(), spec.sample_period_s);
  return p;
}

int trajectory_command(const TrajectoryOptions& o) {
  try {
    const JointPath p = plan_joint_path(o);
    const fs::path dir(o.out_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw ResourceError(o.out_dir + ": cannot create the folder: " + ec.message());
    write_rows(dir / (o.shape + "_position.txt"), p.position_rad);
    write_rows(dir / (o.shape + "_velocity.txt"), p.velocity_rad_s);
    std::vector<std::vector<double>> xyz;
    for (const Vec3& x : p.cartesian.points_m) xyz.push_back({x[0], x[1], x[2]});
    write_rows(dir / (o.shape + "_xyz.txt"), xyz);
    const fs::path task_file = dir / (o.shape + ".yaml");
    std::ofstream(task_file, std::ios::trunc) << task_yaml(o, p, dir);
    // The written task through the run's own reader and checks.
    const TaskConfig task = load_task(task_file.string());
    check_joint_limits(make_trajectory(task.position_path, task.velocity_path, task.sample_period_s,
                                       task.samples_per_trial, task.segments, task.arm.joints.size()),
                       task);
    std::printf("%s: %zu samples (%zu per trial), IK error at most %.3g mm and %.3g mrad, within the joint and "
                "velocity limits\n",
                task_file.c_str(), p.position_rad.size(), p.cartesian.samples_per_segment,
                p.worst_position_error_m * 1e3, p.worst_orientation_error_rad * 1e3);
    return kExitOk;
  } catch (const std::exception& e) {
    return report_error(e, "trajectory " + o.shape + ": ");
  }
}

}  // namespace purkinje::app
