// The bytes on the wire are ROS 2's: a sample written by DdsRobotEndpoint / DdsHardware is
// read back raw (dds_takecdr) and compared with XCDR1 bytes laid out by hand from the
// CDR rules rmw_cyclonedds follows: little-endian, 4-byte encapsulation header 00 01 00 00
// (CDR_LE), then each primitive aligned to its own size (doubles to 8) counted from the
// end of the header; strings as uint32 length including the NUL, then the bytes and NUL;
// sequences as uint32 count, then the elements.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "baxter_core_msgs/msg/JointCommand.h"
#include "dds_fixture.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "sensor_msgs/msg/JointState.h"

namespace purkinje::test {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Reads the first sample on `topic_name` as serialized bytes, encapsulation header included.
class RawReader {
 public:
  RawReader(std::uint32_t domain_id, const dds_topic_descriptor_t* type, const char* topic_name) {
    participant_ = dds_create_participant(domain_id, nullptr, nullptr);
    const dds_entity_t topic = dds_create_topic(participant_, type, topic_name, nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    reader_ = dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
  }
  ~RawReader() { dds_delete(participant_); }

  bool matched() const {
    dds_subscription_matched_status_t status{};
    return dds_get_subscription_matched_status(reader_, &status) == DDS_RETCODE_OK && status.current_count > 0;
  }

  bool take(Bytes& out) const {
    ddsi_serdata* serdata = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader_, &serdata, 1, &info, DDS_ANY_STATE) != 1) return false;
    out.resize(ddsi_serdata_size(serdata));
    ddsi_serdata_to_ser(serdata, 0, out.size(), out.data());
    ddsi_serdata_unref(serdata);
    return true;
  }

 private:
  dds_entity_t participant_ = 0;
  dds_entity_t reader_ = 0;
};

void append_u32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void append_f64(Bytes& b, std::uint64_t ieee754_bits) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(ieee754_bits >> (8 * i)));
}
void append_chars(Bytes& b, const char* s, std::size_t with_nul) {
  for (std::size_t i = 0; i < with_nul; ++i) b.push_back(static_cast<std::uint8_t>(s[i]));
}
void pad_to(Bytes& b, std::size_t align) {
  // Alignment counts from the end of the 4-byte encapsulation header.
  while ((b.size() - 4) % align != 0) b.push_back(0);
}

TEST(DdsWire, JointStateBytesAreRos2Xcdr1) {
  hal::DdsConfig config = baxter_left_arm(140);
  config.joint_names = {"s0", "e1"};
  config.effort_limit_nm = {50.0, 50.0};
  RawReader raw(config.domain_id, &sensor_msgs_msg_dds__JointState__desc, config.state_topic.c_str());
  hal::DdsRobotEndpoint robot(config);
  ASSERT_TRUE(eventually([&] { return raw.matched(); }));

  hal::JointStateMessage message;
  message.stamp_sec = 7;
  message.stamp_nanosec = 250'000'000;
  message.frame_id = "base";
  message.name = {"s0", "e1"};
  message.position = {1.5, -0.25};
  message.velocity = {0.5, 2.0};
  message.effort = {-3.0, 0.0};
  robot.publish(message);

  Bytes expected = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
  append_u32(expected, 7);                    // header.stamp.sec            @0
  append_u32(expected, 250'000'000);          // header.stamp.nanosec        @4
  append_u32(expected, 5);                    // frame_id length with NUL    @8
  append_chars(expected, "base", 5);          //                             @12
  pad_to(expected, 4);
  append_u32(expected, 2);                    // name count                  @20
  append_u32(expected, 3);                    //                             @24
  append_chars(expected, "s0", 3);
  pad_to(expected, 4);
  append_u32(expected, 3);                    //                             @32
  append_chars(expected, "e1", 3);
  pad_to(expected, 4);
  append_u32(expected, 2);                    // position count              @40
  pad_to(expected, 8);                        // XCDR1: doubles align to 8   @48
  append_f64(expected, 0x3FF8000000000000);   // 1.5
  append_f64(expected, 0xBFD0000000000000);   // -0.25
  append_u32(expected, 2);                    // velocity count              @64
  pad_to(expected, 8);                        //                             @72
  append_f64(expected, 0x3FE0000000000000);   // 0.5
  append_f64(expected, 0x4000000000000000);   // 2.0
  append_u32(expected, 2);                    // effort count                @88
  pad_to(expected, 8);                        //                             @96
  append_f64(expected, 0xC008000000000000);   // -3.0
  append_f64(expected, 0x0000000000000000);   // 0.0
  ASSERT_EQ(expected.size(), 4u + 112u);

  Bytes wire;
  ASSERT_TRUE(eventually([&] { return raw.take(wire); }));
  EXPECT_EQ(wire, expected);
}

TEST(DdsWire, JointCommandBytesAreRos2Xcdr1) {
  hal::DdsConfig config = baxter_left_arm(141);
  config.joint_names = {"s0", "e1"};
  config.effort_limit_nm = {50.0, 50.0};
  RawReader raw(config.domain_id, &baxter_core_msgs_msg_dds__JointCommand__desc, config.command_topic.c_str());
  hal::DdsHardware hardware(config);
  ASSERT_TRUE(eventually([&] { return raw.matched(); }));

  JointCommand command;
  command.mode = CommandMode::kTorque;
  command.dof = 2;
  command.torque_nm = {0.5, -1.0};
  ASSERT_TRUE(hardware.write(command));

  Bytes expected = {0x00, 0x01};  // CDR_LE; options (padding count) checked below
  expected.push_back(0x00);
  expected.push_back(0x00);
  append_u32(expected, 3);                   // mode TORQUE_MODE            @0
  append_u32(expected, 2);                   // command count               @4
  append_f64(expected, 0x3FE0000000000000);  // 0.5 (already 8-aligned)     @8
  append_f64(expected, 0xBFF0000000000000);  // -1.0
  append_u32(expected, 2);                   // names count                 @24
  append_u32(expected, 3);                   //                             @28
  append_chars(expected, "s0", 3);
  pad_to(expected, 4);
  append_u32(expected, 3);                   //                             @36
  append_chars(expected, "e1", 3);           // ends @43
  ASSERT_EQ(expected.size(), 4u + 43u);

  Bytes wire;
  ASSERT_TRUE(eventually([&] { return raw.take(wire); }));
  // The payload is padded to a multiple of 4 and the pad count (here 1) goes into the
  // options' low bits (DDS-XTypes 1.3, 7.6.3.1.2); the representation id is the first two.
  ASSERT_EQ(wire.size(), 4u + 44u);
  EXPECT_EQ(wire[3] & 0x3, 1);
  wire[3] = 0;
  expected.push_back(0);
  EXPECT_EQ(wire, expected);
}

}  // namespace
}  // namespace purkinje::test
