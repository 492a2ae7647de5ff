// arm_yaml: the arm file `arm init` writes, every key with the comment saying where it came from.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "arm/actuator_rule.hpp"
#include "arm/arm_init.hpp"
#include "config/number_text.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;

std::string number(double x) { return number_text(x, 6); }

template <class F>
std::string list(std::size_t n, F value) {
  std::string out = "[";
  for (std::size_t j = 0; j < n; ++j) out += (j ? ", " : "") + value(j);
  return out + "]";
}

// The URDF as the arm file names it: relative to the file's folder when both are on one tree.
std::string urdf_from_arm_file(const std::string& urdf_path, const std::string& out_path) {
  const fs::path urdf = fs::absolute(urdf_path).lexically_normal();
  const fs::path folder = fs::absolute(out_path).parent_path().lexically_normal();
  const fs::path relative = urdf.lexically_relative(folder);
  return relative.empty() ? urdf.string() : relative.string();
}

void write_chain(std::ostringstream& y, const ArmDraft& d) {
  const std::size_t n = d.joints.size();
  y << "# " << n << " joints of " << fs::path(d.options.urdf_path).filename().string() << " from '"
    << d.options.base_link << "' to '" << d.options.tip_link << "', written by `purkinje arm init`.\n"
    << "# Paths are relative to this file's folder.\n"
    << "urdf: " << urdf_from_arm_file(d.options.urdf_path, d.options.out_path) << "\n"
    << "# The chain's root: its frame is the world, gravity along its -z.\n"
    << "base_link: " << d.options.base_link << "\n"
    << "# The moving joints between base_link and the tip, base first (the URDF's fixed joints welded in).\n"
    << "joints: " << list(n, [&](std::size_t j) { return d.joints[j]; }) << "\n"
    << "# From the URDF's <limit>, for reference (the loader reads them there, not here):\n"
    << "#   lower_rad:      " << list(n, [&](std::size_t j) { return number(d.chain.joints[j].lower_rad); }) << "\n"
    << "#   upper_rad:      " << list(n, [&](std::size_t j) { return number(d.chain.joints[j].upper_rad); }) << "\n"
    << "#   effort_nm:      " << list(n, [&](std::size_t j) { return number(d.chain.joints[j].effort_nm); }) << "\n"
    << "#   velocity_rad_s: " << list(n, [&](std::size_t j) { return number(d.chain.joints[j].velocity_rad_s); })
    << "\n\n";
}

void write_sea(std::ostringstream& y, const ArmDraft& d) {
  const std::size_t n = d.joints.size();
  y << "# One series elastic actuator per joint, in the order of `joints`.\n"
    << "# Stiffness: as given to `arm init` (0 = a rigid joint: no rotor, the motor torque acts on the link).\n"
    << "# Rotor inertia (reflected through the gearbox) and spring damping are estimates by Baxter's rule:\n"
    << "# the rotor-on-spring mode f = " << number(kRotorModeHz) << " Hz (" << number(kWristRotorModeHz)
    << " Hz on the last three joints, a wrist), J_r = k / (2 pi f)^2,\n"
    << "# damping ratio zeta = " << number(kSpringDampingRatio) << ", b = 2 zeta sqrt(k J_r); 3 significant figures.\n"
    << "sea:\n"
    << "  stiffness_nm_per_rad: " << list(n, [&](std::size_t j) { return number(d.sea[j].stiffness_nm_per_rad); }) << "\n"
    << "  rotor_inertia_kgm2: " << list(n, [&](std::size_t j) { return number(d.sea[j].rotor_inertia_kgm2); }) << "\n"
    << "  damping_nms_per_rad: " << list(n, [&](std::size_t j) { return number(d.sea[j].damping_nms_per_rad); })
    << "\n\n";
}

void write_gains(std::ostringstream& y, const ArmDraft& d) {
  const std::size_t n = d.joints.size();
  y << "# POSITION mode: joint PID on the link angle at position_loop_rate_hz plus gravity compensation.\n"
    << "# By the rule of sim::default_position_gains (app/experiment/gain_rule.hpp): each joint linearised\n"
    << "# (rotor on its spring, the link's own inertia M_jj over " << d.inertia_poses << " poses: the reference pose,\n"
    << "# the middle of each joint's limits, and every corner between each joint's quarter and three-quarter\n"
    << "# points). D puts the slowest pole furthest left with every pole damped zeta >= 0.3, I = 2 P; P is half\n"
    << "# the largest P that rule accepts (past a few hundred N m/rad the slowest pole hardly moves), at most\n"
    << "# effort / " << number(kFullEffortErrorRad) << " rad and M_min (2 pi rate / 20)^2 (a rigid joint's bound). 3 significant figures.\n"
    << "#   reference_pose_rad: " << list(n, [&](std::size_t j) { return number(d.reference_pose_rad[j]); }) << "\n"
    << "#   M_jj_min_kgm2:      " << list(n, [&](std::size_t j) { return number(d.plants[j].link_inertia_min_kgm2); })
    << "\n"
    << "#   M_jj_max_kgm2:      " << list(n, [&](std::size_t j) { return number(d.plants[j].link_inertia_max_kgm2); })
    << "\n"
    << "position_gains:\n"
    << "  p: " << list(n, [&](std::size_t j) { return number(d.gains[j].p); }) << "\n"
    << "  i: " << list(n, [&](std::size_t j) { return number(d.gains[j].i); }) << "\n"
    << "  d: " << list(n, [&](std::size_t j) { return number(d.gains[j].d); }) << "\n"
    << "# The inner PID's rate in POSITION mode (Hz).\n"
    << "position_loop_rate_hz: " << number(kArmInitLoopRateHz) << "\n\n";
}

}  // namespace

std::string arm_yaml(const ArmDraft& d) {
  std::ostringstream y;
  write_chain(y, d);
  write_sea(y, d);
  write_gains(y, d);
  y << "# As in the paper: in torque mode the controller learns all the torque, gravity included.\n"
    << "gravity_compensation_in_torque_mode: false\n\n"
    << "# Baxter's S1 carries a gravity-assist spring its URDF lacks (config/arm/baxter_left.yaml); this arm: none.\n"
    << "s1_assist_spring:\n"
    << "  enabled: false\n\n"
    << "# Integration (sim_simbody/README.md): ros2, a Rosenbrock-W step linearly implicit in the SEA springs\n"
    << "# and dampers, one step per hold of the command; the local error allowed per step; the step's cap (s).\n"
    << "integrator: ros2\n"
    << "integrator_accuracy: 3.0e-3\n"
    << "integrator_max_step_s: 2.0e-3\n";
  return y.str();
}

}  // namespace purkinje::app
