#include "simbody_chain.hpp"

namespace purkinje::sim::detail {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

namespace {

Rotation axis_to_z(const ChainJoint& joint) {
  return Rotation(SimTK::UnitVec3(to_vec3(joint.axis)), SimTK::ZAxis);
}

}  // namespace

Transform joint_inboard_frame(const ChainJoint& joint) {
  Rotation R_PJ;
  R_PJ.setRotationFromThreeAnglesThreeAxes(SimTK::SpaceRotationSequence, joint.origin_rpy_rad[0],
                                           SimTK::XAxis, joint.origin_rpy_rad[1], SimTK::YAxis,
                                           joint.origin_rpy_rad[2], SimTK::ZAxis);
  return Transform(R_PJ * axis_to_z(joint), to_vec3(joint.origin_xyz_m));
}

Transform joint_outboard_frame(const ChainJoint& joint) { return Transform(axis_to_z(joint)); }

SimTK::MassProperties mass_properties(const Inertial& inertial) {
  const auto& I = inertial.inertia_com_kgm2;
  const Vec3 com = to_vec3(inertial.com_m);
  // Simbody wants the inertia about the body origin; the URDF gives it about the COM.
  const SimTK::Inertia about_com(Vec3(I[0], I[1], I[2]), Vec3(I[3], I[4], I[5]));
  return SimTK::MassProperties(inertial.mass_kg, com,
                               about_com.shiftFromMassCenter(-com, inertial.mass_kg));
}

std::vector<SimTK::MobilizedBody::Pin> add_chain(SimTK::SimbodyMatterSubsystem& matter,
                                                 const Chain& chain) {
  std::vector<SimTK::MobilizedBody::Pin> links;
  links.reserve(chain.joints.size());
  SimTK::MobilizedBody parent = matter.Ground();
  for (const ChainJoint& joint : chain.joints) {
    links.emplace_back(parent, joint_inboard_frame(joint),
                       SimTK::Body::Rigid(mass_properties(joint.lumped)),
                       joint_outboard_frame(joint));
    parent = links.back();
  }
  return links;
}

}  // namespace purkinje::sim::detail
