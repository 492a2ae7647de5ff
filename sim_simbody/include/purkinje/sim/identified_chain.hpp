// The chain and friction the simulated arm runs on: the URDF's, or the URDF's geometry with
// identified dynamics (ArmConfig::dynamics): its inertial values replace the links', and its
// friction replaces the URDF's damping, which the chain then carries as zero.
#pragma once

#include <vector>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::sim {

// Throws SimulationError naming dynamics.source, the joint and the field: entries not
// one per joint, a link that is no rigid body (inertial_inconsistency), a negative viscous or
// Coulomb term, a smooth-sign width <= 0, a non-finite value.
Chain with_identified_dynamics(Chain chain, const IdentifiedDynamics& dynamics);

// load_urdf_chain of the config's URDF, then its dynamics if it has any.
Chain load_arm_chain(const ArmConfig& config);

// One entry per joint of the config's identified friction; empty without identified dynamics.
std::vector<JointFriction> arm_friction(const ArmConfig& config);

}  // namespace purkinje::sim
