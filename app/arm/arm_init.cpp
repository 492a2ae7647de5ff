#include "arm/arm_init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "arm/actuator_rule.hpp"
#include "config/exit_code.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/joint_types.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje::app {
namespace {

// x to `digits` significant figures, the precision the shipped arm file states its gains with.
double round_to(double x, int digits) {
  if (x == 0.0) return 0.0;
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
  return std::round(x * scale) / scale;
}

std::vector<double> stiffness_per_joint(const ArmInitOptions& o, const std::vector<std::string>& joints) {
  if (o.rigid && !o.stiffness_nm_per_rad.empty())
    throw ConfigError("--sea and --rigid: expected one of them (--rigid is stiffness 0 on every joint)");
  const std::size_t n = o.stiffness_nm_per_rad.size();
  if (n == 0) return std::vector<double>(joints.size(), 0.0);
  if (n != 1 && n != joints.size())
    throw ConfigError("--sea: expected 1 stiffness (for all joints) or " + std::to_string(joints.size()) +
                      " (one per joint, base to tip), got " + std::to_string(n));
  for (double k : o.stiffness_nm_per_rad)
    if (!(k >= 0.0 && k <= 1e6))
      throw ConfigError("--sea: expected stiffnesses in [0, 1e6] N m/rad (0: rigid), got " + std::to_string(k));
  return n == 1 ? std::vector<double>(joints.size(), o.stiffness_nm_per_rad[0]) : o.stiffness_nm_per_rad;
}

// The arm's limits as the loop and the trajectory checks use them: both must be > 0.
void check_limits(const std::string& urdf_path, const sim::Chain& chain) {
  for (const sim::ChainJoint& j : chain.joints) {
    if (!(j.velocity_rad_s > 0.0))
      throw UrdfError(urdf_path + ": joint '" + j.name + "': <limit velocity> must be > 0 rad/s (trajectories are "
                      "checked against it), got 0");
    if (!(j.effort_nm > 0.0))
      throw UrdfError(urdf_path + ": joint '" + j.name + "': <limit effort> must be > 0 N m");
  }
}

// The poses M_jj's range is taken over: the middle of the limits, and every corner of the box
// between each joint's quarter and three-quarter points (one joint at a time past 8 joints).
std::vector<JointVector> inertia_poses(const sim::Chain& chain) {
  const std::size_t n = chain.joints.size();
  auto at = [&](std::size_t j, double f) {
    return chain.joints[j].lower_rad + f * (chain.joints[j].upper_rad - chain.joints[j].lower_rad);
  };
  JointVector middle{};
  for (std::size_t j = 0; j < n; ++j) middle[j] = at(j, 0.5);
  std::vector<JointVector> poses = {middle};
  for (std::size_t corner = 0; corner < (std::size_t{1} << n); ++corner) {
    JointVector q = middle;
    for (std::size_t j = 0; j < n; ++j) q[j] = at(j, (corner >> j) & 1U ? 0.75 : 0.25);
    poses.push_back(q);
  }
  return poses;
}

std::vector<JointPlant> joint_plants(const ArmDraft& d, const std::vector<JointVector>& poses) {
  sim::ArmConfig arm;
  arm.urdf_path = d.options.urdf_path;
  arm.base_link = d.options.base_link;
  arm.joints = d.joints;
  arm.s1_assist.enabled = false;
  const JointDynamics dynamics = make_joint_dynamics(arm);
  std::vector<JointPlant> plants(d.joints.size());
  for (std::size_t j = 0; j < plants.size(); ++j) {
    plants[j].joint = d.joints[j];
    plants[j].sea = d.sea[j];
    plants[j].link_damping_nms_per_rad = dynamics.damping_nms_per_rad[j];
    plants[j].link_inertia_min_kgm2 = 1e300;
  }
  for (const JointVector& q : poses) {
    const JointVector m = dynamics.inertia_kgm2(q);
    for (std::size_t j = 0; j < plants.size(); ++j) {
      plants[j].link_inertia_min_kgm2 = std::min(plants[j].link_inertia_min_kgm2, m[j]);
      plants[j].link_inertia_max_kgm2 = std::max(plants[j].link_inertia_max_kgm2, m[j]);
    }
  }
  return plants;
}

}  // namespace

ArmDraft draft_arm(const ArmInitOptions& options) {
  ArmDraft d;
  d.options = options;
  d.joints = sim::chain_joints_between(options.urdf_path, options.base_link, options.tip_link);
  if (d.joints.size() > kMaxJoints)
    throw UrdfError(options.urdf_path + ": " + std::to_string(d.joints.size()) + " moving joints between '" +
                    options.base_link + "' and '" + options.tip_link + "', expected at most " +
                    std::to_string(kMaxJoints));
  d.chain = sim::load_urdf_chain(options.urdf_path, options.base_link, d.joints);
  check_limits(options.urdf_path, d.chain);
  const std::vector<double> k = stiffness_per_joint(options, d.joints);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    d.rotor_mode_hz.push_back(rotor_mode_hz(j, d.joints.size()));
    const sim::SeaParams exact = sea_for_stiffness(k[j], d.rotor_mode_hz[j]);
    d.sea.push_back({exact.stiffness_nm_per_rad, round_to(exact.rotor_inertia_kgm2, 3),
                     round_to(exact.damping_nms_per_rad, 3)});
    const sim::ChainJoint& cj = d.chain.joints[j];
    d.reference_pose_rad.push_back(0.5 * (cj.lower_rad + cj.upper_rad));
  }
  const std::vector<JointVector> poses = inertia_poses(d.chain);
  d.inertia_poses = poses.size();
  d.plants = joint_plants(d, poses);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const RuleGains g = choose_position_gains(d.plants[j], d.chain.joints[j].effort_nm, kArmInitLoopRateHz);
    // Written to 3 figures: P and I = 2 P exactly, D rounded (half a percent at most).
    const double p = round_to(g.gains.p, 3);
    d.gains.push_back({p, kRuleIntegralPerP * p, round_to(design_position_gains(d.plants[j], p).gains.d, 3)});
  }
  return d;
}

int arm_init(const ArmInitOptions& options) {
  try {
    const ArmDraft d = draft_arm(options);
    const std::string text = arm_yaml(d);
    std::ofstream out(options.out_path, std::ios::trunc);
    if (!out || !(out << text) || !out.flush())
      throw ResourceError(options.out_path + ": cannot write the arm file");
    std::printf("%s: %zu joints from '%s' to '%s'\n", options.out_path.c_str(), d.joints.size(),
                options.base_link.c_str(), options.tip_link.c_str());
    for (std::size_t j = 0; j < d.joints.size(); ++j)
      std::printf("  %-12s k %8.1f  J_r %.3g  b %.3g  P %.3g  I %.3g  D %.3g  (M %.3g..%.3g kg m^2)\n",
                  d.joints[j].c_str(), d.sea[j].stiffness_nm_per_rad, d.sea[j].rotor_inertia_kgm2,
                  d.sea[j].damping_nms_per_rad, d.gains[j].p, d.gains[j].i, d.gains[j].d,
                  d.plants[j].link_inertia_min_kgm2, d.plants[j].link_inertia_max_kgm2);
    return kExitOk;
  } catch (const std::exception& e) {
    return report_error(e, "arm init: ");
  }
}

}  // namespace purkinje::app
