// Builds a Chain as Simbody pin-jointed bodies; shared by ArmModel and SimbodyArm so
// both simulate the same arm.
#pragma once

#include <vector>

#include <Simbody.h>

#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::sim::detail {

// Joint frame in its parent link, z along the joint axis (Simbody pins turn about z).
SimTK::Transform joint_inboard_frame(const ChainJoint& joint);
// Child link frame in the pin's outboard frame: the axis rotation undone.
SimTK::Transform joint_outboard_frame(const ChainJoint& joint);

SimTK::MassProperties mass_properties(const Inertial& inertial);

// Pins from Ground (the base link) out to the last link, base to tip.
std::vector<SimTK::MobilizedBody::Pin> add_chain(SimTK::SimbodyMatterSubsystem& matter,
                                                 const Chain& chain);

inline SimTK::Vec3 to_vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace purkinje::sim::detail
