#include "config/arm_config_file.hpp"

#include <filesystem>

#include "config/identified_dynamics_file.hpp"
#include "config/number_text.hpp"
#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"

namespace purkinje::app {
namespace {

// A rotor below this would make the rotor-on-spring mode too fast for any integrator step.
constexpr double kMinRotorInertiaKgm2 = 1e-6;

}  // namespace

sim::ArmConfig load_arm_config(const std::string& path) {
  YamlMap root(load_yaml_file(path), path);
  sim::ArmConfig arm;
  arm.urdf_path = resolve_relative_to(path, root.text("urdf"));
  if (!is_existing_file(arm.urdf_path))
    throw ConfigError(root.origin("urdf") + ": urdf: expected an existing URDF file, got '" + arm.urdf_path +
                      "' (relative paths resolve against " + path + "'s folder)");
  arm.base_link = root.text("base_link", arm.base_link);

  const YAML::Node joints = root.node("joints");
  if (!joints.IsSequence() || joints.size() == 0 || joints.size() > kMaxJoints)
    root.fail(joints, "joints", "a list of 1 to " + std::to_string(kMaxJoints) + " joint names");
  arm.joints.clear();
  for (const YAML::Node& j : joints) {
    if (!j.IsScalar()) root.fail(j, "joints", "a list of joint names");
    arm.joints.push_back(j.Scalar());
  }
  const std::size_t dof = arm.joints.size();

  YamlMap sea = root.map("sea");
  // Stiffness 0 is a rigid joint (sim/arm_config.hpp): no rotor, so its rotor inertia may be 0.
  const auto k = sea.numbers("stiffness_nm_per_rad", dof, 0.0, 1e6);
  const auto inertia = sea.numbers("rotor_inertia_kgm2", dof, 0.0, 100.0);
  const auto damping = sea.numbers("damping_nms_per_rad", dof, 0.0, 1e4);
  for (std::size_t i = 0; i < dof; ++i)
    if (k[i] > 0.0 && inertia[i] < kMinRotorInertiaKgm2)
      throw ConfigError(sea.origin("rotor_inertia_kgm2") + ": sea.rotor_inertia_kgm2[" + std::to_string(i) + "] (" +
                        arm.joints[i] + "): expected a number in [1e-06, 100] for a joint with a spring (stiffness > 0; "
                        "0 only for a rigid joint), got " + number_text(inertia[i], 6));
  sea.reject_unknown_keys();
  arm.sea.resize(dof);
  for (std::size_t i = 0; i < dof; ++i) arm.sea[i] = {k[i], inertia[i], damping[i]};

  YamlMap gains = root.map("position_gains");
  const auto p = gains.numbers("p", dof, 0.0, 1e6);
  const auto i_gain = gains.numbers("i", dof, 0.0, 1e6);
  const auto d = gains.numbers("d", dof, 0.0, 1e6);
  gains.reject_unknown_keys();
  arm.position_gains.resize(dof);
  for (std::size_t i = 0; i < dof; ++i) arm.position_gains[i] = {p[i], i_gain[i], d[i]};

  arm.position_loop_rate_hz = root.number("position_loop_rate_hz", arm.position_loop_rate_hz, 1.0, 1e5);
  arm.gravity_compensation_in_torque_mode =
      root.flag("gravity_compensation_in_torque_mode", arm.gravity_compensation_in_torque_mode);
  if (std::optional<YamlMap> spring = root.optional_map("s1_assist_spring")) {
    arm.s1_assist.enabled = spring->flag("enabled", arm.s1_assist.enabled);
    arm.s1_assist.offset_nm = spring->number("offset_nm", arm.s1_assist.offset_nm, -1e3, 1e3);
    arm.s1_assist.slope_nm_per_rad = spring->number("slope_nm_per_rad", arm.s1_assist.slope_nm_per_rad, -1e3, 1e3);
    spring->reject_unknown_keys();
  }
  if (root.has("dynamics"))
    arm.dynamics = load_identified_dynamics(resolve_relative_to(path, root.text("dynamics")), arm, root.origin("dynamics"));
  arm.integrator = root.choice("integrator", {"ros2", "rk_merson", "semi_explicit_euler2"}, arm.integrator);
  arm.integrator_accuracy = root.number("integrator_accuracy", arm.integrator_accuracy, 1e-12, 1e-1);
  arm.integrator_max_step_s = root.number("integrator_max_step_s", arm.integrator_max_step_s, 1e-6, 1.0);
  root.reject_unknown_keys();
  return arm;
}

}  // namespace purkinje::app
