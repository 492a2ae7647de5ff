// config/dds/*.yaml read into the DDS settings: the shipped files, the Cyclone file beside
// them, the partition, the stale rule against the state rate, the domain from ROS_DOMAIN_ID.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "config/dds_config_file.hpp"
#include "purkinje/types/error.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::read_text;
using purkinje::app::testing::TempDir;
namespace app = purkinje::app;
namespace hal = purkinje::hal;

const std::string kSource = PURKINJE_SOURCE_DIR;

TEST(DdsConfigFile, ShippedConfigIsTheRos2BaxterDefault) {
  const app::DdsFile f = app::load_dds_file(kSource + "/config/dds/robot.yaml");
  EXPECT_EQ(f.dds.domain_id, 0u);
  EXPECT_EQ(f.dds.state_topic, "rt/robot/joint_states");
  EXPECT_EQ(f.dds.command_topic, "rt/robot/limb/left/joint_command");
  EXPECT_EQ(f.dds.joint_names.size(), 7u);
  EXPECT_EQ(f.dds.qos.reliability, hal::DdsQos::Reliability::kReliable);
  EXPECT_EQ(f.dds.qos.durability, hal::DdsQos::Durability::kVolatile);
  EXPECT_EQ(f.dds.qos.history_depth, 1);
  EXPECT_EQ(f.dds.stale_after_ticks, 3u);  // three 500 Hz state periods of a 500 Hz loop
  EXPECT_EQ(f.dds.position_mode_id, 1);  // baxter_core_msgs/JointCommand POSITION_MODE
  EXPECT_EQ(f.dds.torque_mode_id, 3);    // TORQUE_MODE
  EXPECT_TRUE(f.cyclonedds_uri.empty()) << "the loopback config applies only when asked for";
  EXPECT_EQ(f.sim_robot.command_timeout_s, 0.2);
  EXPECT_FALSE(f.sim_robot.gravity_compensation.has_value());
}

TEST(DdsConfigFile, CycloneUriIsResolvedAgainstTheFile) {
  TempDir dir;
  std::string text = read_text(kSource + "/config/dds/robot.yaml");
  text += "cyclonedds_uri: cyclonedds-loopback.xml\n";
  const std::string path = kSource + "/config/dds/robot.yaml";  // the neighbour of the shipped XML
  const std::string copy = dir.write("robot.yaml", text);
  EXPECT_THROW(app::load_dds_file(copy), purkinje::ConfigError);  // no such file next to the copy
  dir.write("cyclonedds-loopback.xml", read_text(kSource + "/config/dds/cyclonedds-loopback.xml"));
  EXPECT_EQ(app::load_dds_file(copy).cyclonedds_uri, "file://" + (dir.path() / "cyclonedds-loopback.xml").string());
  EXPECT_TRUE(app::load_dds_file(path).cyclonedds_uri.empty());
}

TEST(DdsConfigFile, PartitionIsReadAndAPatternRefused) {
  TempDir dir;
  const std::string base = read_text(kSource + "/config/dds/robot.yaml");
  EXPECT_TRUE(app::load_dds_file(kSource + "/config/dds/robot.yaml").dds.partition.empty());
  EXPECT_EQ(app::load_dds_file(dir.write("own.yaml", base + "partition: purkinje\n")).dds.partition, "purkinje");
  // A pattern would also match other graphs' partitions: the file is named and the form given.
  const std::string bad = dir.write("bad.yaml", base + "partition: \"purk*\"\n");
  try {
    app::load_dds_file(bad);
    FAIL() << "a partition pattern was accepted";
  } catch (const purkinje::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find("partition"), std::string::npos) << what;
    EXPECT_NE(what.find("without wildcards"), std::string::npos) << what;
  }
}

// 100 Hz state into a 500 Hz loop: 5 ticks between two states. The default stale rule is three
// state periods (15 ticks); fewer than 6 would trip between every two states and is refused.
TEST(DdsConfigFile, StaleAfterTicksFollowsTheStateRateAndARuleThatWouldTripIsRefused) {
  TempDir dir;
  app::DdsFile f = app::load_dds_file(kSource + "/config/dds/baxter.yaml");
  app::fit_to_loop(f, 500.0, false);
  EXPECT_EQ(f.dds.stale_after_ticks, 15u);
  EXPECT_TRUE(f.dds.suppress_gravity_compensation);  // the arm file leaves gravity to the controller
  app::fit_to_loop(f, 500.0, true);
  EXPECT_FALSE(f.dds.suppress_gravity_compensation);

  const std::string base = read_text(kSource + "/config/dds/baxter.yaml");
  const std::string five = dir.write("five.yaml", base + "stale_after_ticks: 5\n");
  app::DdsFile g = app::load_dds_file(five);
  try {
    app::fit_to_loop(g, 500.0, false);
    FAIL() << "a stale rule shorter than a state period was accepted";
  } catch (const purkinje::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(five + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("stale_after_ticks: expected at least 6"), std::string::npos) << what;
  }
  app::DdsFile six = app::load_dds_file(dir.write("six.yaml", base + "stale_after_ticks: 6\n"));
  app::fit_to_loop(six, 500.0, false);
  EXPECT_EQ(six.dds.stale_after_ticks, 6u);
}

// The config key wins over ROS_DOMAIN_ID; without it the variable is used, as rmw does.
TEST(DdsConfigFile, DomainComesFromTheKeyElseRosDomainId) {
  TempDir dir;
  const std::string base = read_text(kSource + "/config/dds/robot.yaml");
  const std::string keyed = dir.write("keyed.yaml", base + "domain_id: 17\n");
  setenv("ROS_DOMAIN_ID", "42", 1);
  const app::DdsFile from_env = app::load_dds_file(kSource + "/config/dds/robot.yaml");
  const app::DdsFile from_key = app::load_dds_file(keyed);
  setenv("ROS_DOMAIN_ID", "300", 1);
  EXPECT_THROW(app::load_dds_file(kSource + "/config/dds/robot.yaml"), purkinje::ConfigError);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(from_env.dds.domain_id, 42u);
  EXPECT_EQ(from_env.domain_source, "ROS_DOMAIN_ID");
  EXPECT_EQ(from_key.dds.domain_id, 17u);
  EXPECT_EQ(from_key.domain_source, "config");
  EXPECT_EQ(app::load_dds_file(kSource + "/config/dds/robot.yaml").dds.domain_id, 0u);
}

}  // namespace
