// A ROS 2 node's view of purkinje, from another DDS implementation: a Fast DDS 2.9 participant
// (ROS 2's default middleware) with ROS 2's topic and type names, types generated from our IDL
// by fastddsgen. It joins a live run late (Cyclone on `lo`, without multicast: the loopback
// config's unicast peer and this participant's 127.0.0.1 initial peer find each other), decodes
// joint states, commands, the live-plot topic and ros_discovery_info, and drives sim-robot in
// POSITION mode. Domains 200..209 are this file's.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "child_process.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/Float64MultiArrayPubSubTypes.h"
#include "temp_dir.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using purkinje::app::testing::ChildProcess;
using purkinje::app::testing::TempDir;
using Clock = std::chrono::steady_clock;

const std::string kSource = PURKINJE_SOURCE_DIR;
const std::string kProgram = PURKINJE_PROGRAM;
const std::vector<std::string> kLeftArm = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped robot.yaml on `domain`; stale after 250 ticks (0.5 s) so a loaded machine's
// stalls do not end the run.
std::string robot_yaml(const TempDir& dir, int domain) {
  std::string text = read_text(kSource + "/config/dds/robot.yaml");
  const auto set = [&text](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  set("# domain_id: 0", "domain_id: " + std::to_string(domain));
  set("# stale_after_ticks: 3", "stale_after_ticks: 250");
  return dir.write("robot.yaml", text);
}

template <class Predicate>
bool eventually(Predicate predicate, double bound_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(bound_s);
  while (!predicate()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// A participant as ROS 2's rmw_fastrtps would make one on loopback: UDP on 127.0.0.1 only,
// and 127.0.0.1 as initial peer (unicast discovery: lo has no multicast here).
class FastDdsNode {
 public:
  explicit FastDdsNode(int domain) {
    dds::DomainParticipantQos qos;
    qos.name("purkinje_fastdds_test");
    // For measuring only (docs/dds.md): a stock participant, Fast DDS's own defaults.
    if (std::getenv("PURKINJE_FASTDDS_STOCK_PARTICIPANT") != nullptr) {
      participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      return;
    }
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
    qos.transport().use_builtin_transports = false;
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    // For measuring only: without it the node relies on Cyclone's announcements alone.
    if (std::getenv("PURKINJE_FASTDDS_NO_INITIAL_PEER") == nullptr)
      qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~FastDdsNode() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool ok() const { return participant_ != nullptr && publisher_ != nullptr && subscriber_ != nullptr; }

  dds::DataReader* reader(dds::TopicDataType* type, const std::string& topic_name, bool transient_local = false) {
    dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    if (transient_local) qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    return subscriber_->create_datareader(topic(type, topic_name), qos);
  }
  dds::DataWriter* writer(dds::TopicDataType* type, const std::string& topic_name) {
    dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
    return publisher_->create_datawriter(topic(type, topic_name), qos);
  }

 private:
  dds::Topic* topic(dds::TopicDataType* type, const std::string& name) {
    dds::TypeSupport support(type);
    support.register_type(participant_);
    return participant_->create_topic(name, support.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  }
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

// Every sample taken so far, of one type.
template <class T>
std::vector<T> take_all(dds::DataReader* reader) {
  std::vector<T> out;
  T sample;
  dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    if (info.valid_data) out.push_back(sample);
  return out;
}

ChildProcess start(const std::vector<std::string>& args, const TempDir& dir, const std::string& log) {
  return ChildProcess(kProgram, args, kSource, (dir.path() / log).string());
}

TEST(FastDdsNode, JoinsALiveRunLateAndDecodesStatesCommandsLiveTopicsAndTheGraph) {
  TempDir dir;
  const std::string config = robot_yaml(dir, 200);
  ChildProcess robot = start({"sim-robot", "--config", config, "--seconds", "300", "--realtime"}, dir, "robot.log");
  const std::filesystem::path out = dir.path() / "run";
  // Long enough to outlast a slow discovery on a loaded machine; `ctl stop` ends it.
  ChildProcess run = start({"run", "config/tasks/circle.yaml", "--controller", "position", "--trials", "1000", "--hal", "dds",
                            "--dds-config", config, "--realtime", "--telemetry", "none", "--out", out.string()},
                           dir, "run.log");
  ASSERT_TRUE(robot.started() && run.started());
  // Late: the run is past its start approach and scoring trials before this node exists.
  ASSERT_TRUE(eventually([&] { return read_text(out / "trials.csv").find("\n0,") != std::string::npos; }, 120.0))
      << read_text(dir.path() / "run.log") << read_text(dir.path() / "robot.log");

  const auto joined = Clock::now();
  FastDdsNode node(200);
  ASSERT_TRUE(node.ok());
  dds::DataReader* states = node.reader(new sensor_msgs::msg::dds_::JointState_PubSubType(), "rt/robot/joint_states");
  dds::DataReader* commands =
      node.reader(new baxter_core_msgs::msg::dds_::JointCommand_PubSubType(), "rt/robot/limb/left/joint_command");
  dds::DataReader* errors =
      node.reader(new std_msgs::msg::dds_::Float64MultiArray_PubSubType(), "rt/purkinje/tracking_error_rad");
  dds::DataReader* graph =
      node.reader(new rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType(), "ros_discovery_info", true);
  ASSERT_TRUE(states && commands && errors && graph);

  std::vector<sensor_msgs::msg::dds_::JointState_> got_states;
  ASSERT_TRUE(eventually([&] {
    for (auto& s : take_all<sensor_msgs::msg::dds_::JointState_>(states)) got_states.push_back(s);
    return !got_states.empty();
  }, 60.0)) << "no joint state reached the late Fast DDS node";
  const double discovered_s = std::chrono::duration<double>(Clock::now() - joined).count();
  std::fprintf(stderr, "fastdds: first joint state %.3f s after the late node was created\n", discovered_s);
  RecordProperty("first_state_after_join_s", std::to_string(discovered_s));

  std::vector<baxter_core_msgs::msg::dds_::JointCommand_> got_commands;
  std::vector<std_msgs::msg::dds_::Float64MultiArray_> got_errors;
  std::map<std::string, std::pair<std::size_t, std::size_t>> nodes;  // name -> readers, writers
  ASSERT_TRUE(eventually([&] {
    for (auto& s : take_all<sensor_msgs::msg::dds_::JointState_>(states)) got_states.push_back(s);
    for (auto& c : take_all<baxter_core_msgs::msg::dds_::JointCommand_>(commands)) got_commands.push_back(c);
    for (auto& e : take_all<std_msgs::msg::dds_::Float64MultiArray_>(errors)) got_errors.push_back(e);
    for (auto& info : take_all<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_>(graph))
      for (auto& n : info.node_entities_info_seq())
        nodes[n.node_name().to_string()] = {n.reader_gid_seq().size(), n.writer_gid_seq().size()};
    return got_states.size() >= 100 && got_commands.size() >= 100 && got_errors.size() >= 10 && nodes.size() >= 2;
  }, 60.0)) << got_states.size() << " states, " << got_commands.size() << " commands, " << got_errors.size()
            << " live samples, " << nodes.size() << " nodes";

  // State: the arm's joints, stamped, finite; time moves forward.
  const auto& last = got_states.back();
  EXPECT_EQ(last.name(), kLeftArm);
  ASSERT_EQ(last.position().size(), 7u);
  for (double q : last.position()) EXPECT_TRUE(std::isfinite(q));
  EXPECT_GT(last.header().stamp().sec(), got_states.front().header().stamp().sec() - 1);
  // Commands: POSITION_MODE (1) from the position controller, one per joint, named.
  for (const auto& c : got_commands) {
    EXPECT_EQ(c.mode(), 1);
    EXPECT_EQ(c.names(), kLeftArm);
    ASSERT_EQ(c.command().size(), 7u);
  }
  // Live plot: one error per joint, small while the position controller tracks (Table III:
  // the factory's MAE 0.077 rad; the ideal position control tracks far inside 0.5 rad).
  ASSERT_EQ(got_errors.back().data().size(), 7u);
  for (double e : got_errors.back().data()) EXPECT_LT(std::abs(e), 0.5);
  // The graph `ros2 node list` shows: both nodes, with their readers and writers.
  ASSERT_EQ(nodes.count("purkinje_controller"), 1u);
  ASSERT_EQ(nodes.count("purkinje_sim_robot"), 1u);
  EXPECT_GE(nodes["purkinje_controller"].first, 1u);   // joint_states
  EXPECT_GE(nodes["purkinje_controller"].second, 3u);  // joint_command, two live topics
  EXPECT_GE(nodes["purkinje_sim_robot"].first, 2u);    // joint_command, suppress_gravity_compensation
  EXPECT_EQ(nodes["purkinje_sim_robot"].second, 1u);   // joint_states

  ChildProcess stop = start({"ctl", "--run", out.string(), "stop"}, dir, "ctl.log");
  EXPECT_EQ(stop.wait_exit(60.0), std::optional<int>(0)) << read_text(dir.path() / "ctl.log");
  const std::optional<int> code = run.wait_exit(120.0);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_text(dir.path() / "run.log");
}

// The node in charge: it reads sim-robot's state and commands a POSITION target 0.2 rad
// from it on s1 and e1; the arm goes there. Tolerance: sim-robot's default position gains
// settle within 1 s to well under 0.01 rad (tests/sim position control); 5 s are given.
TEST(FastDdsNode, DrivesSimRobotInPositionMode) {
  TempDir dir;
  const std::string config = robot_yaml(dir, 201);
  ChildProcess robot = start({"sim-robot", "--config", config, "--seconds", "300", "--realtime"}, dir, "robot.log");
  ASSERT_TRUE(robot.started());
  FastDdsNode node(201);
  ASSERT_TRUE(node.ok());
  dds::DataReader* states = node.reader(new sensor_msgs::msg::dds_::JointState_PubSubType(), "rt/robot/joint_states");
  dds::DataWriter* commands =
      node.writer(new baxter_core_msgs::msg::dds_::JointCommand_PubSubType(), "rt/robot/limb/left/joint_command");
  ASSERT_TRUE(states && commands);

  std::vector<double> start_q;
  ASSERT_TRUE(eventually([&] {
    auto got = take_all<sensor_msgs::msg::dds_::JointState_>(states);
    if (!got.empty()) start_q = got.back().position();
    return !start_q.empty();
  }, 60.0)) << read_text(dir.path() / "robot.log");
  ASSERT_EQ(start_q.size(), 7u);
  std::vector<double> target = start_q;
  target[1] += 0.2;
  target[3] += 0.2;

  baxter_core_msgs::msg::dds_::JointCommand_ command;
  command.mode(1);  // POSITION_MODE
  command.names(kLeftArm);
  command.command(target);
  std::vector<double> now_q = start_q;
  const bool reached = eventually([&] {
    commands->write(&command);  // streamed: sim-robot holds after 0.2 s without one, as Baxter
    auto got = take_all<sensor_msgs::msg::dds_::JointState_>(states);
    if (!got.empty()) now_q = got.back().position();
    for (std::size_t j = 0; j < 7; ++j)
      if (std::abs(now_q[j] - target[j]) > 0.01) return false;
    return true;
  }, 30.0);
  EXPECT_TRUE(reached) << "s1 " << now_q[1] << " of " << target[1] << ", e1 " << now_q[3] << " of " << target[3] << "\n"
                       << read_text(dir.path() / "robot.log");
}

}  // namespace
