// sim-robot's state as Baxter publishes it (the full joint list) and the switch that turns its
// gravity compensation off while the suppression topic comes.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "config/dds_config_file.hpp"
#include "purkinje/hal/dds_messages.hpp"
#include "tools/sim_robot_state.hpp"

namespace {

namespace app = purkinje::app;
namespace hal = purkinje::hal;

const std::string kSource = PURKINJE_SOURCE_DIR;

TEST(SimRobotGravity, CompensationIsBackWithinBaxtersWindowWhenSuppressionStops) {
  app::GravityCompensationSwitch on(true);
  bool changed = false;
  EXPECT_TRUE(on.update(false, changed));
  EXPECT_FALSE(changed);
  EXPECT_FALSE(on.update(true, changed));
  EXPECT_TRUE(changed);
  EXPECT_TRUE(on.update(false, changed));  // no suppression within kWindowS (0.2 s): back on
  EXPECT_TRUE(changed);
  EXPECT_EQ(on.suppressions(), 1u);
  app::GravityCompensationSwitch off(false);
  EXPECT_FALSE(off.update(false, changed));
}

// Baxter's joint_states: head, both arms and grippers in one message; the arm's joints carry
// the measured state, the others stand at zero.
TEST(SimRobotState, PublishesTheFullJointListWithTheArmsJointsMeasured) {
  const app::DdsFile f = app::load_dds_file(kSource + "/config/dds/baxter.yaml");
  ASSERT_GT(f.sim_robot.published_joints.size(), 14u);
  purkinje::JointState state;
  state.dof = 7;
  for (std::size_t j = 0; j < 7; ++j) state.position_rad[j] = 0.1 * static_cast<double>(j + 1);
  const hal::JointStateMessage m = app::robot_state_message(state, f.dds.joint_names, f.sim_robot.published_joints, 12.5);
  EXPECT_EQ(m.name, f.sim_robot.published_joints);
  EXPECT_EQ(m.stamp_sec, 12);
  EXPECT_EQ(m.stamp_nanosec, 500'000'000u);
  for (std::size_t i = 0; i < m.name.size(); ++i) {
    const auto at = std::find(f.dds.joint_names.begin(), f.dds.joint_names.end(), m.name[i]);
    const double expected = at == f.dds.joint_names.end() ? 0.0 : 0.1 * static_cast<double>(at - f.dds.joint_names.begin() + 1);
    EXPECT_EQ(m.position[i], expected) << m.name[i];
  }
  EXPECT_EQ(f.dds.state_rate_hz, 100.0);
}

}  // namespace
