#include "dds_entities.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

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

Gid gid_of(dds_entity_t entity) {
  dds_guid_t guid{};
  checked(dds_get_guid(entity, &guid), "dds: entity guid");
  Gid gid{};
  static_assert(sizeof guid.v <= sizeof(Gid));
  std::memcpy(gid.data(), guid.v, sizeof guid.v);
  return gid;
}

namespace {

// Domains this process created with a configuration of its own, shared by every participant
// on them (both ends of a test live in one process): deleting a domain deletes its participants.
struct CreatedDomain {
  dds_entity_t entity = 0;
  int participants = 0;
};
std::mutex g_domains_mutex;
std::map<std::uint32_t, CreatedDomain> g_domains;

// The domain with `fragment` added to $CYCLONEDDS_URI's configuration, as rmw_cyclonedds does.
// False when the fragment is empty or the domain already exists (then its configuration stands).
bool acquire_domain(std::uint32_t domain_id, const std::string& fragment, const std::string& who) {
  if (fragment.empty()) return false;
  std::lock_guard lock(g_domains_mutex);
  auto it = g_domains.find(domain_id);
  if (it == g_domains.end()) {
    const char* env = std::getenv("CYCLONEDDS_URI");
    const std::string config = (env != nullptr && *env != '\0' ? std::string(env) + "," : std::string()) + fragment;
    dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) return false;  // made before, without us
    const std::size_t from = config.find("<Interfaces>"), to = config.find("</Interfaces>");
    if (domain < 0 && from != std::string::npos && to != std::string::npos) {
      // The user's Cyclone file names its interface already: that choice stands.
      std::string without = config;
      without.erase(from, to + std::strlen("</Interfaces>") - from);
      domain = dds_create_domain(domain_id, without.c_str());
    }
    checked(domain, (who + ": domain (ROS discovery settings)").c_str());
    it = g_domains.emplace(domain_id, CreatedDomain{domain, 0}).first;
  }
  ++it->second.participants;
  return true;
}

void release_domain(std::uint32_t domain_id) {
  std::lock_guard lock(g_domains_mutex);
  const auto it = g_domains.find(domain_id);
  if (it == g_domains.end() || --it->second.participants > 0) return;
  dds_delete(it->second.entity);
  g_domains.erase(it);
}

dds_entity_t in_partition(dds_entity_t participant, const std::string& partition, bool publisher,
                          const std::string& who) {
  if (partition.empty()) return participant;
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t entity =
      publisher ? dds_create_publisher(participant, q, nullptr) : dds_create_subscriber(participant, q, nullptr);
  dds_delete_qos(q);
  return checked(entity, (who + (publisher ? ": publisher (partition)" : ": subscriber (partition)")).c_str());
}

void copy_name(char* out, std::size_t capacity, const std::string& text) {
  const std::size_t n = std::min(text.size(), capacity - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace

DdsParticipant::DdsParticipant(const DdsConfig& config, std::string who, std::string node_name)
    : who_(std::move(who)), node_namespace_(config.node_namespace), node_name_(std::move(node_name)),
      domain_id_(config.domain_id) {
  own_domain_ = acquire_domain(domain_id_, config.cyclone_fragment, who_);
  try {
    dds_qos_t* q = dds_create_qos();
    // rmw_cyclonedds marks its participants so; ROS 2 tools read it as the security enclave.
    const char enclave[] = "enclave=/;";
    dds_qset_userdata(q, enclave, sizeof enclave - 1);
    const dds_entity_t p = dds_create_participant(domain_id_, q, nullptr);
    dds_delete_qos(q);
    participant_.reset(checked(p, (who_ + ": participant").c_str()));
    publisher_ = in_partition(p, config.partition, true, who_);
    subscriber_ = in_partition(p, config.partition, false, who_);
    if (!node_name_.empty()) {
      // rmw's graph topic: the default partition, reliable, transient local, keep-last 1.
      const dds_entity_t topic =
          checked(dds_create_topic(p, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc, "ros_discovery_info",
                                   nullptr, nullptr),
                  (who_ + ": ros_discovery_info topic").c_str());
      dds_qos_t* info_qos = make_qos({DdsQos::Reliability::kReliable, DdsQos::Durability::kTransientLocal, 1});
      discovery_writer_ = dds_create_writer(p, topic, info_qos, nullptr);
      dds_delete_qos(info_qos);
      checked(discovery_writer_, (who_ + ": ros_discovery_info writer").c_str());
      announce();
    }
  } catch (...) {
    participant_.reset();
    if (own_domain_) release_domain(domain_id_);
    throw;
  }
}

DdsParticipant::~DdsParticipant() { close(); }

void DdsParticipant::close() noexcept {
  if (participant_.get() == 0) return;
  participant_.reset();
  if (own_domain_) release_domain(domain_id_);
  own_domain_ = false;
}

dds_entity_t DdsParticipant::topic(const dds_topic_descriptor_t* type, const std::string& name) {
  return checked(dds_create_topic(participant_.get(), type, name.c_str(), nullptr, nullptr),
                 (who_ + ": topic " + name).c_str());
}

dds_entity_t DdsParticipant::writer(const dds_topic_descriptor_t* type, const std::string& topic_name,
                                    const DdsQos& qos) {
  const dds_entity_t t = topic(type, topic_name);
  dds_qos_t* q = make_qos(qos);
  const dds_entity_t w = dds_create_writer(publisher_, t, q, nullptr);
  dds_delete_qos(q);
  checked(w, (who_ + ": writer " + topic_name).c_str());
  writers_.push_back(gid_of(w));
  announce();
  return w;
}

dds_entity_t DdsParticipant::reader(const dds_topic_descriptor_t* type, const std::string& topic_name,
                                    const DdsQos& qos, const dds_listener_t* listener) {
  const dds_entity_t t = topic(type, topic_name);
  dds_qos_t* q = make_qos(qos);
  const dds_entity_t r = dds_create_reader(subscriber_, t, q, listener);
  dds_delete_qos(q);
  checked(r, (who_ + ": reader " + topic_name).c_str());
  readers_.push_back(gid_of(r));
  announce();
  return r;
}

// The participant's whole node list, as rmw rewrites it on every change (keep-last 1).
void DdsParticipant::announce() {
  if (discovery_writer_ == 0) return;
  std::vector<rmw_dds_common_msg_dds__Gid_> readers(readers_.size()), writers(writers_.size());
  for (std::size_t i = 0; i < readers_.size(); ++i) std::memcpy(readers[i].data, readers_[i].data(), readers_[i].size());
  for (std::size_t i = 0; i < writers_.size(); ++i) std::memcpy(writers[i].data, writers_[i].data(), writers_[i].size());
  rmw_dds_common_msg_dds__NodeEntitiesInfo_ node{};
  copy_name(node.node_namespace, sizeof node.node_namespace, node_namespace_);
  copy_name(node.node_name, sizeof node.node_name, node_name_);
  const auto n_readers = static_cast<std::uint32_t>(readers.size());
  const auto n_writers = static_cast<std::uint32_t>(writers.size());
  node.reader_gid_seq = {n_readers, n_readers, readers.data(), false};
  node.writer_gid_seq = {n_writers, n_writers, writers.data(), false};
  rmw_dds_common_msg_dds__ParticipantEntitiesInfo_ info{};
  const Gid self = gid_of(participant_.get());
  std::memcpy(info.gid.data, self.data(), self.size());
  info.node_entities_info_seq = {1, 1, &node, false};
  checked(dds_write(discovery_writer_, &info), (who_ + ": ros_discovery_info write").c_str());
}

}  // namespace purkinje::hal::detail
