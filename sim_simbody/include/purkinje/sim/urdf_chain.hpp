// A serial chain of revolute joints read from a URDF, reduced to what a rigid-body
// model needs: each moving link carries the mass of every link welded to it.
//
// The Baxter URDF tags each link <gravity>0</gravity>: a trick of its maker's Gazebo
// simulator, which fakes the robot's gravity compensation that way. We ignore the tags
// and apply gravity, as the real arm feels it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "purkinje/types/error.hpp"

namespace purkinje::sim {

struct Inertial {
  double mass_kg = 0.0;
  std::array<double, 3> com_m{};               // in the link frame
  std::array<double, 6> inertia_com_kgm2{};    // ixx iyy izz ixy ixz iyz about the COM, link axes
};

struct ChainJoint {
  std::string name;
  std::string child_link;
  std::array<double, 3> origin_xyz_m{};    // child frame in the parent link frame
  std::array<double, 3> origin_rpy_rad{};
  std::array<double, 3> axis{0.0, 0.0, 1.0};  // unit, in the child (joint) frame
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double effort_nm = 0.0;
  double velocity_rad_s = 0.0;
  double damping_nms_per_rad = 0.0;
  double friction_nm = 0.0;
  Inertial lumped;  // child link + all fixed descendants lumped into it
};

struct Chain {
  std::string base_link;
  std::vector<ChainJoint> joints;  // base to tip, each the parent of the next
  // End-effector point (origin of left_gripper or the deepest fixed frame) in the last
  // moving link's frame.
  std::array<double, 3> tool_offset_m{};
};

// Parses with urdfdom; throws UrdfError on malformed XML, a missing joint, a joint that
// is not revolute, a non-unit axis, a zero or negative mass, a non-finite number, a bad
// <limit>, or joints that do not form one chain from base_link in the order given.
// The moving joints on the path from base_link down to tip_link, base first (fixed joints
// skipped): the `joints` an arm file lists. Throws UrdfError on an unknown link, a tip not
// below the base, a joint on the path that is not revolute (continuous, prismatic: no bounds
// the arm can take), a branch (a link of the path with a second moving joint), or no moving joint.
std::vector<std::string> chain_joints_between(const std::string& urdf_path, const std::string& base_link,
                                              const std::string& tip_link);

Chain load_urdf_chain(const std::string& urdf_path, const std::string& base_link,
                      const std::vector<std::string>& joint_names);

}  // namespace purkinje::sim
