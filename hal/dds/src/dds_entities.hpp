// Cyclone DDS plumbing shared by both ends of the wire: entity ownership, QoS, matching.
#pragma once

#include <dds/dds.h>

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

// The publisher and subscriber of `partition` (created), or the participant itself when it is
// empty (its implicit ones: the default partition).
dds_entity_t make_publisher(dds_entity_t participant, const std::string& partition);
dds_entity_t make_subscriber(dds_entity_t participant, const std::string& partition);

// Polls the matched statuses until the writer and the reader each see a peer.
bool wait_matched(dds_entity_t writer, dds_entity_t reader, double timeout_s);

}  // namespace purkinje::hal::detail
