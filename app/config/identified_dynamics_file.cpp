#include "config/identified_dynamics_file.hpp"

#include <cmath>

#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"

namespace purkinje::app {
namespace {

// A mass or inertia outside these is a unit error, not an arm (the prior's is 0.1-6 kg).
constexpr double kMaxMass_kg = 1e4, kMaxLength_m = 100.0, kMaxInertia_kgm2 = 1e4, kMaxTorque_nm = 1e4;

std::string joint_list(const std::vector<std::string>& joints) {
  std::string out;
  for (const auto& j : joints) out += (out.empty() ? "" : ", ") + j;
  return "[" + out + "]";
}

sim::Inertial read_link(YamlMap link, const std::string& joint) {
  const std::string name = link.text("joint");
  if (name != joint) link.fail(link.node("joint"), "joint", "'" + joint + "' (the arm's joints, in order)");
  sim::Inertial in;
  in.mass_kg = link.number("mass_kg", 1e-9, kMaxMass_kg);
  const auto com = link.numbers("com_m", 3, -kMaxLength_m, kMaxLength_m);
  const auto inertia = link.numbers("inertia_com_kgm2", 6, -kMaxInertia_kgm2, kMaxInertia_kgm2);
  std::copy(com.begin(), com.end(), in.com_m.begin());
  std::copy(inertia.begin(), inertia.end(), in.inertia_com_kgm2.begin());
  if (const std::string why = sim::inertial_inconsistency(in); !why.empty())
    link.fail(link.node("inertia_com_kgm2"), "inertia_com_kgm2",
              "a rigid body's inertia about the COM (ixx iyy izz ixy ixz iyz): " + why);
  link.reject_unknown_keys();
  return in;
}

void check_spring(YamlMap& root, const sim::AssistSpring& arm_spring, const std::string& named_at) {
  YamlMap spring = root.map("identified_with_s1_assist_spring");
  const bool enabled = spring.flag("enabled", false);
  const double offset = spring.number("offset_nm", 0.0, -1e3, 1e3);
  const double slope = spring.number("slope_nm_per_rad", 0.0, -1e3, 1e3);
  spring.reject_unknown_keys();
  // The torques were fitted with this spring subtracted: another spring would move S1's offset.
  const bool same = enabled == arm_spring.enabled &&
                    (!enabled || (std::abs(offset - arm_spring.offset_nm) <= 1e-9 * (1.0 + std::abs(offset)) &&
                                  std::abs(slope - arm_spring.slope_nm_per_rad) <= 1e-9 * (1.0 + std::abs(slope))));
  if (!same)
    throw ConfigError(root.origin("identified_with_s1_assist_spring") +
                      ": identified_with_s1_assist_spring: expected the arm's own s1_assist_spring (" +
                      (arm_spring.enabled ? "enabled, offset_nm " + std::to_string(arm_spring.offset_nm) +
                                                ", slope_nm_per_rad " + std::to_string(arm_spring.slope_nm_per_rad)
                                          : std::string("disabled")) +
                      ", the arm of " + named_at + "): identify the arm again with the spring it has");
}

}  // namespace

sim::IdentifiedDynamics load_identified_dynamics(const std::string& path, const sim::ArmConfig& arm,
                                                 const std::string& named_at) {
  if (!is_existing_file(path))
    throw ConfigError(named_at + ": dynamics: expected an existing file written by `purkinje identify-dynamics`, got '" +
                      path + "' (relative paths resolve against the arm file's folder)");
  YamlMap root(load_yaml_file(path), path);
  const std::size_t dof = arm.joints.size();
  const YAML::Node joints = root.node("joints");
  std::vector<std::string> names;
  if (joints.IsSequence())
    for (const YAML::Node& j : joints) names.push_back(j.IsScalar() ? j.Scalar() : std::string());
  if (names != arm.joints) root.fail(joints, "joints", "the arm's joints " + joint_list(arm.joints));
  check_spring(root, arm.s1_assist, named_at);

  sim::IdentifiedDynamics d;
  d.source = path;
  const YAML::Node links = root.node("links");
  if (!links.IsSequence() || links.size() != dof)
    root.fail(links, "links", "a list of " + std::to_string(dof) + " links, one per joint");
  for (std::size_t j = 0; j < dof; ++j)
    d.links.push_back(read_link(YamlMap(links[j], path, "links[" + std::to_string(j) + "]"), arm.joints[j]));

  YamlMap friction = root.map("friction");
  const auto viscous = friction.numbers("viscous_nms_per_rad", dof, 0.0, kMaxTorque_nm);
  const auto coulomb = friction.numbers("coulomb_nm", dof, 0.0, kMaxTorque_nm);
  const auto width = friction.numbers("coulomb_velocity_rad_s", dof, 1e-6, 1e3);
  const auto offset = friction.numbers("offset_nm", dof, -kMaxTorque_nm, kMaxTorque_nm);
  friction.reject_unknown_keys();
  for (std::size_t j = 0; j < dof; ++j) d.friction.push_back({viscous[j], coulomb[j], width[j], offset[j]});
  root.reject_unknown_keys();
  return d;
}

}  // namespace purkinje::app
