// Tiny URDFs written to the test's temp dir, and the pendulum they describe.
#pragma once

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "purkinje/sim/arm_config.hpp"

namespace purkinje::sim::test {

inline std::string write_urdf(const std::string& file_name, const std::string& xml) {
  const std::string path = ::testing::TempDir() + file_name;
  std::ofstream(path) << xml;
  return path;
}

// A point mass on a massless rod: one revolute joint about y, hanging down at q = 0.
struct PendulumSpec {
  double mass_kg = 1.0;
  double length_m = 0.5;
  double damping_nms_per_rad = 0.0;
  double effort_nm = 50.0;
};

inline std::string pendulum_urdf(const PendulumSpec& p) {
  return R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="world"/>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 -)" + std::to_string(p.length_m) + R"(" rpy="0 0 0"/>
      <mass value=")" + std::to_string(p.mass_kg) + R"("/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="hinge" type="revolute">
    <parent link="world"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort=")" + std::to_string(p.effort_nm) + R"(" lower="-3.1" upper="3.1" velocity="10"/>
    <dynamics damping=")" + std::to_string(p.damping_nms_per_rad) + R"(" friction="0"/>
  </joint>
  <joint name="tip_fixed" type="fixed">
    <parent link="bob"/>
    <child link="tip"/>
    <origin xyz="0 0 -)" + std::to_string(p.length_m) + R"(" rpy="0 0 0"/>
  </joint>
</robot>
)";
}

inline ArmConfig pendulum_config(const std::string& urdf_path) {
  ArmConfig c;
  c.urdf_path = urdf_path;
  c.base_link = "world";
  c.joints = {"hinge"};
  c.s1_assist.enabled = false;
  return c;
}

inline ArmConfig baxter_config() {
  ArmConfig c;
  c.urdf_path = PURKINJE_BAXTER_URDF;
  return c;
}

// A pose inside every joint's range, away from singularities, for the Baxter arm tests.
inline constexpr JointVector kBaxterPose = {0.3, -0.6, -0.4, 1.2, 0.5, 0.9, -0.7, 0.0};

inline JointCommand position_command(const JointVector& q) {
  JointCommand c;
  c.mode = CommandMode::kPosition;
  c.dof = 7;
  c.position_rad = q;
  return c;
}

// No motor torque on the pendulum's one joint.
inline JointCommand zero_torque() {
  JointCommand c;
  c.mode = CommandMode::kTorque;
  c.dof = 1;
  return c;
}

}  // namespace purkinje::sim::test
