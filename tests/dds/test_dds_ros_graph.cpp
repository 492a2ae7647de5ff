// What a real Baxter and a ROS 2 graph expect of the backend beyond the two topics: one
// writer of the state (a second robot on the domain is refused, a restarted one taken),
// Baxter's gravity-compensation suppression topic, the ros_discovery_info announcement
// `ros2 node list` reads, and the ROS 2 environment variables read as rmw reads them.
// Domains 190..199 are this file's.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dds_fixture.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/hal/ros_environment.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

namespace purkinje::test {
namespace {

using hal::DdsConfig;
using hal::DdsHardware;
using hal::DdsRobotEndpoint;

DdsConfig stale_after(std::uint32_t domain, std::uint32_t ticks) {
  DdsConfig c = baxter_left_arm(domain);
  c.stale_after_ticks = ticks;
  return c;
}

// Reads until a fresh (accepted) state has been seen by read(); false on timeout.
bool read_fresh(DdsHardware& hardware, std::uint64_t accepted_before, JointState& state) {
  return eventually([&] { return hardware.counters().accepted > accepted_before; }) && hardware.read(state).is_ok();
}

TEST(DdsStateWriter, ASecondLiveRobotOnTheDomainFaultsTheReadAndIsNeverMixedIn) {
  const DdsConfig config = stale_after(190, 3);
  DdsHardware hardware(config);
  DdsRobotEndpoint first(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0));
  first.publish(joint_state_message(config, 1));
  JointState state;
  ASSERT_TRUE(read_fresh(hardware, 0, state));

  // Another robot publishing the same joints, 0.3 rad apart (the jump the finding saw).
  DdsRobotEndpoint second(config);
  ASSERT_TRUE(eventually([&] { return hardware.counters().state_writers == 2; }, 10.0));
  hal::JointStateMessage other = joint_state_message(config, 2);
  for (double& q : other.position) q += 0.3;
  second.publish(other);
  ASSERT_TRUE(eventually([&] { return hardware.counters().rejected_other_writer >= 1; }));
  const Status read = hardware.read(state);
  EXPECT_FALSE(read.is_ok());
  EXPECT_FALSE(read.is_stale());  // an error: the loop stops, nothing more is commanded
  EXPECT_STREQ(read.message, DdsHardware::kSecondWriterMessage);
  EXPECT_EQ(state.position_rad[0], 0.125);  // the first robot's, never the second's
  EXPECT_EQ(hardware.counters().accepted, 1u);
}

TEST(DdsStateWriter, ARestartedRobotTakesOverOnceTheOldOneWentStale) {
  const DdsConfig config = stale_after(191, 3);
  DdsHardware hardware(config);
  auto first = std::make_unique<DdsRobotEndpoint>(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0));
  first->publish(joint_state_message(config, 100));
  JointState state;
  ASSERT_TRUE(read_fresh(hardware, 0, state));
  first.reset();
  for (std::uint32_t i = 0; i < config.stale_after_ticks; ++i) hardware.read(state);
  ASSERT_TRUE(hardware.read(state).is_stale());

  // The new robot's clock may be behind the old one's: its state is taken all the same.
  DdsRobotEndpoint restarted(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0));
  hal::JointStateMessage moved = joint_state_message(config, 5);
  moved.position[0] = -0.5;
  restarted.publish(moved);
  ASSERT_TRUE(read_fresh(hardware, 1, state));
  EXPECT_EQ(state.position_rad[0], -0.5);
  EXPECT_EQ(hardware.counters().writer_changes, 1u);
  EXPECT_EQ(hardware.counters().rejected_other_writer, 0u);
}

JointCommand command(CommandMode mode, std::size_t dof) {
  JointCommand c;
  c.mode = mode;
  c.dof = dof;
  return c;
}

// Baxter's SDK: std_msgs/Empty faster than 5 Hz suppresses its gravity compensation; quieter,
// it comes back within 0.2 s. The backend sends it while torque commands flow, never in position.
TEST(DdsGravitySuppression, SentWhileTorqueCommandsFlowAndStoppedByAPositionCommand) {
  DdsConfig config = baxter_left_arm(192);
  config.suppress_gravity_compensation = true;
  DdsHardware hardware(config);
  DdsRobotEndpoint robot(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0));
  constexpr double kBaxterWindowS = 0.2;  // 5 Hz

  const auto keep_writing = [&](CommandMode mode, auto done) {
    return eventually([&] {
      hardware.write(command(mode, 7));
      return done();
    }, 10.0);
  };
  std::uint64_t received = 0;
  ASSERT_TRUE(keep_writing(CommandMode::kTorque, [&] { return robot.gravity_suppressed(kBaxterWindowS, &received); }));
  ASSERT_TRUE(keep_writing(CommandMode::kTorque, [&] {
    robot.gravity_suppressed(kBaxterWindowS, &received);
    return received >= 3;
  }));
  // Position mode: the robot's compensation must come back (the approach, the loop's hold).
  ASSERT_TRUE(keep_writing(CommandMode::kPosition, [&] { return !robot.gravity_suppressed(kBaxterWindowS); }));
  const std::uint64_t sent = hardware.counters().gravity_suppressions;
  EXPECT_GE(sent, 3u);
  // Still none while position commands flow (200 more of them published).
  const std::uint64_t published = hardware.counters().commands_published;
  ASSERT_TRUE(keep_writing(CommandMode::kPosition, [&] { return hardware.counters().commands_published >= published + 200; }));
  EXPECT_EQ(hardware.counters().gravity_suppressions, sent);
}

TEST(DdsGravitySuppression, NeverSentWhenTheConfigLeavesGravityToTheRobot) {
  const DdsConfig config = baxter_left_arm(193);
  DdsHardware hardware(config);
  DdsRobotEndpoint robot(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0));
  ASSERT_TRUE(eventually([&] {
    hardware.write(command(CommandMode::kTorque, 7));
    return hardware.counters().commands_published >= 200;  // 200 x the 50 us poll: past 5 Hz's window
  }, 10.0));
  EXPECT_EQ(hardware.counters().gravity_suppressions, 0u);
  EXPECT_FALSE(robot.gravity_suppressed(1e3));
}

// ros_discovery_info as rmw publishes it: per participant, one node with the GIDs (GUIDs,
// zero-padded to 24 bytes) of its readers and writers.
struct Announced {
  std::string ns, name;
  std::size_t readers = 0, writers = 0;
  bool gids_of_this_participant = true;  // every GID shares the participant's 12-byte prefix
  bool padded = true;
};

std::map<std::string, Announced> read_graph(std::uint32_t domain, std::size_t nodes) {
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  const dds_entity_t topic = dds_create_topic(participant, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                              "ros_discovery_info", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);  // a late joiner gets each writer's last
  // The type has no key: one instance for all writers, so keep-last 1 would keep one node.
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  std::map<std::string, Announced> out;
  eventually([&] {
    void* samples[4] = {};
    dds_sample_info_t infos[4];
    const int n = dds_take(reader, samples, infos, 4, 4);
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto& info = *static_cast<const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_*>(samples[k]);
      for (std::uint32_t i = 0; i < info.node_entities_info_seq._length; ++i) {
        const auto& node = info.node_entities_info_seq._buffer[i];
        Announced a{node.node_namespace, node.node_name, node.reader_gid_seq._length, node.writer_gid_seq._length};
        const auto check = [&](const rmw_dds_common_msg_dds__Gid_& gid) {
          a.gids_of_this_participant &= std::memcmp(gid.data, info.gid.data, 12) == 0;
          for (int b = 16; b < 24; ++b) a.padded &= gid.data[b] == 0;
        };
        for (std::uint32_t r = 0; r < node.reader_gid_seq._length; ++r) check(node.reader_gid_seq._buffer[r]);
        for (std::uint32_t w = 0; w < node.writer_gid_seq._length; ++w) check(node.writer_gid_seq._buffer[w]);
        out[a.name] = a;
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    return out.size() >= nodes;
  }, 10.0);
  dds_delete(participant);
  return out;
}

TEST(DdsRosGraph, EachEndAnnouncesItsNodeWithItsReadersAndWriters) {
  DdsConfig config = baxter_left_arm(194);
  config.suppress_gravity_compensation = true;
  config.live_topic_prefix = "rt/purkinje/";
  DdsHardware hardware(config);
  DdsRobotEndpoint robot(config);
  const auto graph = read_graph(config.domain_id, 2);  // joins after both: transient local
  ASSERT_EQ(graph.count(config.node_name), 1u);
  ASSERT_EQ(graph.count(config.robot_node_name), 1u);
  const Announced& controller = graph.at(config.node_name);
  EXPECT_EQ(controller.ns, "/");
  EXPECT_EQ(controller.readers, 1u);  // joint_states
  EXPECT_EQ(controller.writers, 4u);  // joint_command, suppress_gravity_compensation, two live topics
  EXPECT_TRUE(controller.gids_of_this_participant);
  EXPECT_TRUE(controller.padded);
  const Announced& sim_robot = graph.at(config.robot_node_name);
  EXPECT_EQ(sim_robot.readers, 2u);  // joint_command, suppress_gravity_compensation
  EXPECT_EQ(sim_robot.writers, 1u);  // joint_states
  EXPECT_TRUE(sim_robot.gids_of_this_participant);
}

TEST(RosEnvironment, ReadAsRmwReadsIt) {
  std::map<std::string, std::string> env;
  const auto get = [&env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_FALSE(hal::read_ros_environment(get).domain_id.has_value());
  EXPECT_EQ(hal::read_ros_environment(get).range, hal::DiscoveryRange::kSystemDefault);
  env["ROS_DOMAIN_ID"] = "42";
  env["ROS_LOCALHOST_ONLY"] = "1";
  EXPECT_EQ(hal::read_ros_environment(get).domain_id, std::optional<std::uint32_t>(42));
  EXPECT_EQ(hal::read_ros_environment(get).range, hal::DiscoveryRange::kLocalhost);
  env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "subnet";  // Iron's variable wins over Humble's
  EXPECT_EQ(hal::read_ros_environment(get).range, hal::DiscoveryRange::kSubnet);
  env["ROS_STATIC_PEERS"] = "192.168.1.20;robot.local";
  EXPECT_EQ(hal::read_ros_environment(get).static_peers, (std::vector<std::string>{"192.168.1.20", "robot.local"}));
  for (const auto& [name, bad] : std::vector<std::pair<std::string, std::string>>{
           {"ROS_DOMAIN_ID", "233"}, {"ROS_DOMAIN_ID", "-1"}, {"ROS_DOMAIN_ID", "7x"},
           {"ROS_AUTOMATIC_DISCOVERY_RANGE", "everywhere"}, {"ROS_STATIC_PEERS", "a\"/><x"}}) {
    auto saved = env;
    env[name] = bad;
    try {
      hal::read_ros_environment(get);
      ADD_FAILURE() << name << "=" << bad << " accepted";
    } catch (const purkinje::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name + "='" + bad + "'"), std::string::npos) << e.what();
    }
    env = saved;
  }
}

// LOCALHOST as rmw_cyclonedds makes it: bound to 127.0.0.1, peers found by unicast there.
// Cyclone takes the XML (a bad fragment fails the participant) and both ends still match.
TEST(RosEnvironment, LocalhostDiscoveryIsValidCycloneXmlAndBothEndsMatch) {
  EXPECT_EQ(hal::cyclone_discovery_fragment(hal::DiscoveryRange::kSubnet, {}), "");
  DdsConfig config = baxter_left_arm(195);
  config.cyclone_fragment = hal::cyclone_discovery_fragment(hal::DiscoveryRange::kLocalhost, {});
  EXPECT_NE(config.cyclone_fragment.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  DdsHardware hardware(config);
  DdsRobotEndpoint robot(config);
  EXPECT_TRUE(hardware.wait_for_peer(10.0));
  config.domain_id = 196;
  config.cyclone_fragment = "<CycloneDDS><Domain><General><NoSuchSetting/></General></Domain></CycloneDDS>";
  EXPECT_THROW(DdsHardware broken(config), purkinje::DdsError);
}

}  // namespace
}  // namespace purkinje::test
