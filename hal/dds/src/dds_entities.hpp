// Cyclone DDS plumbing shared by both ends of the wire: the participant (its domain, its
// partition's publisher and subscriber), topics, readers and writers with the config's QoS,
// the ROS 2 graph record of what it made, and matching waits. Written once for DdsHardware
// and DdsRobotEndpoint.
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/hal/dds_config.hpp"

namespace purkinje::hal::detail {

// Owns a DDS entity; deleting a participant deletes its children.
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t entity) noexcept : entity_(entity) {}
  ~DdsEntity() { reset(); }
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;

  dds_entity_t get() const noexcept { return entity_; }
  // Deletes the held entity, then holds `entity`.
  void reset(dds_entity_t entity = 0) noexcept;

 private:
  dds_entity_t entity_ = 0;
};

// Throws DdsError "<what>: <Cyclone's message>" when `result` is negative.
dds_entity_t checked(dds_entity_t result, const char* what);

// Reader and writer QoS from the config; writers are forced to XCDR1, the only data
// representation rmw_cyclonedds accepts.
dds_qos_t* make_qos(const DdsQos& qos);

// Polls the matched statuses until the writer and the reader each see a peer.
bool wait_matched(dds_entity_t writer, dds_entity_t reader, double timeout_s);

// A ROS 2 GID: the entity's 16-byte DDS GUID, zero-padded (rmw_cyclonedds' convention).
using Gid = std::array<std::uint8_t, 24>;
Gid gid_of(dds_entity_t entity);

// One participant and what it made. Entities are created in the participant's domain, which
// the config's `cyclone_fragment` (ROS_LOCALHOST_ONLY and kin) configures when set.
// Off-RT; the ros_discovery_info announcement is rewritten whenever a reader or writer is
// added, as rmw does.
class DdsParticipant {
 public:
  // `who` prefixes every error ("dds hardware"); `node_name` is the ROS 2 node it announces.
  DdsParticipant(const DdsConfig& config, std::string who, std::string node_name);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  dds_entity_t get() const noexcept { return participant_.get(); }
  // `topic` in the config's partition; `qos` as configured (XCDR1).
  dds_entity_t writer(const dds_topic_descriptor_t* type, const std::string& topic, const DdsQos& qos);
  dds_entity_t reader(const dds_topic_descriptor_t* type, const std::string& topic, const DdsQos& qos,
                      const dds_listener_t* listener = nullptr);
  // Deletes the participant (and so waits for a running listener) before members go.
  void close() noexcept;

 private:
  dds_entity_t topic(const dds_topic_descriptor_t* type, const std::string& name);
  void announce();

  std::string who_;
  std::string node_namespace_;
  std::string node_name_;
  std::uint32_t domain_id_ = 0;
  bool own_domain_ = false;  // this participant holds a reference on a created domain
  DdsEntity participant_;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  dds_entity_t discovery_writer_ = 0;
  std::vector<Gid> readers_;
  std::vector<Gid> writers_;
};

}  // namespace purkinje::hal::detail
