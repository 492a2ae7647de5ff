#include "purkinje/sim/identified_chain.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "purkinje/types/error.hpp"

namespace purkinje::sim {

Chain with_identified_dynamics(Chain chain, const IdentifiedDynamics& d) {
  const std::size_t dof = chain.joints.size();
  const auto fail = [&](const std::string& what) { throw SimulationError(d.source + ": " + what); };
  if (d.links.size() != dof || d.friction.size() != dof)
    fail("expected one link and one friction entry per joint (" + std::to_string(dof) + "), got " +
         std::to_string(d.links.size()) + " and " + std::to_string(d.friction.size()));
  for (std::size_t j = 0; j < dof; ++j) {
    ChainJoint& joint = chain.joints[j];
    if (const std::string why = inertial_inconsistency(d.links[j]); !why.empty())
      fail("links[" + std::to_string(j) + "] (" + joint.name + "): not a rigid body: " + why);
    const JointFriction& f = d.friction[j];
    if (!std::isfinite(f.viscous_nms_per_rad) || !std::isfinite(f.coulomb_nm) || !std::isfinite(f.offset_nm) ||
        !(f.viscous_nms_per_rad >= 0.0 && f.coulomb_nm >= 0.0 && f.coulomb_velocity_rad_s > 0.0 &&
          std::isfinite(f.coulomb_velocity_rad_s)))
      fail("friction of " + joint.name + ": expected finite viscous >= 0, coulomb >= 0, coulomb_velocity > 0");
    joint.lumped = d.links[j];
    joint.damping_nms_per_rad = 0.0;  // the identified viscous term is the joint's damping
  }
  return chain;
}

Chain load_arm_chain(const ArmConfig& config) {
  Chain chain = load_urdf_chain(config.urdf_path, config.base_link, config.joints);
  return config.dynamics ? with_identified_dynamics(std::move(chain), *config.dynamics) : chain;
}

std::vector<JointFriction> arm_friction(const ArmConfig& config) {
  return config.dynamics ? config.dynamics->friction : std::vector<JointFriction>{};
}

}  // namespace purkinje::sim
