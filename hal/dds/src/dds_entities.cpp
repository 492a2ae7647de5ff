#include "dds_entities.hpp"

#include "purkinje/types/error.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace purkinje::hal::detail {

void DdsEntity::reset(dds_entity_t entity) noexcept {
  if (entity_ > 0) dds_delete(entity_);
  entity_ = entity;
}

dds_entity_t checked(dds_entity_t result, const char* what) {
  if (result < 0) throw DdsError(std::string(what) + ": " + dds_strretcode(result));
  return result;
}

dds_qos_t* make_qos(const DdsQos& qos) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, qos.reliability == DdsQos::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                            : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, qos.durability == DdsQos::Durability::kVolatile ? DDS_DURABILITY_VOLATILE
                                                                         : DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, qos.history_depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

namespace {

using CreateInPartition = dds_entity_t (*)(dds_entity_t, const dds_qos_t*, const dds_listener_t*);

dds_entity_t in_partition(dds_entity_t participant, const std::string& partition, CreateInPartition create,
                          const char* what) {
  if (partition.empty()) return participant;
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t entity = create(participant, q, nullptr);
  dds_delete_qos(q);
  return checked(entity, what);
}

}  // namespace

dds_entity_t make_publisher(dds_entity_t participant, const std::string& partition) {
  return in_partition(participant, partition, &dds_create_publisher, "dds publisher (partition)");
}

dds_entity_t make_subscriber(dds_entity_t participant, const std::string& partition) {
  return in_partition(participant, partition, &dds_create_subscriber, "dds subscriber (partition)");
}

bool wait_matched(dds_entity_t writer, dds_entity_t reader, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    dds_publication_matched_status_t publication{};
    dds_subscription_matched_status_t subscription{};
    if (dds_get_publication_matched_status(writer, &publication) == DDS_RETCODE_OK &&
        dds_get_subscription_matched_status(reader, &subscription) == DDS_RETCODE_OK &&
        publication.current_count > 0 && subscription.current_count > 0)
      return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace purkinje::hal::detail
