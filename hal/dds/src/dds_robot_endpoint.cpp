#include "purkinje/hal/dds_robot_endpoint.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "baxter_core_msgs/msg/JointCommand.h"
#include "dds_entities.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "std_msgs/msg/Empty.h"

namespace purkinje::hal {
namespace {

dds_sequence_double view(const std::vector<double>& values) {
  const auto n = static_cast<std::uint32_t>(values.size());
  return {n, n, const_cast<double*>(values.data()), false};
}

}  // namespace

struct DdsRobotEndpoint::Impl {
  explicit Impl(DdsConfig c) : config(std::move(c)) {}
  static void on_command(dds_entity_t reader, void* arg);
  static void on_suppression(dds_entity_t reader, void* arg);

  DdsConfig config;
  std::unique_ptr<detail::DdsParticipant> participant;
  dds_entity_t state_writer = 0;
  dds_entity_t command_reader = 0;
  dds_entity_t suppression_reader = 0;

  mutable std::mutex mutex;
  mutable std::condition_variable arrived;
  ReceivedCommand latest;
  std::uint64_t suppressions = 0;
  std::chrono::steady_clock::time_point last_suppression{};
};

void DdsRobotEndpoint::Impl::on_suppression(dds_entity_t reader, void* arg) {
  auto& s = *static_cast<Impl*>(arg);
  void* samples[1] = {};
  dds_sample_info_t info;
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (info.valid_data) {
      std::lock_guard lock(s.mutex);
      ++s.suppressions;
      s.last_suppression = std::chrono::steady_clock::now();
    }
    dds_return_loan(reader, samples, 1);
  }
}

void DdsRobotEndpoint::Impl::on_command(dds_entity_t reader, void* arg) {
  auto& s = *static_cast<Impl*>(arg);
  void* samples[1] = {};
  dds_sample_info_t info;
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    const auto received = std::chrono::steady_clock::now();
    if (info.valid_data) {
      const auto& sample = *static_cast<const baxter_core_msgs_msg_dds__JointCommand_*>(samples[0]);
      JointCommandMessage message;
      message.mode = sample.mode;
      message.command.assign(sample.command._buffer, sample.command._buffer + sample.command._length);
      for (std::uint32_t i = 0; i < sample.names._length; ++i) message.names.emplace_back(sample.names._buffer[i]);
      {
        std::lock_guard lock(s.mutex);
        s.latest.message = std::move(message);
        s.latest.received = received;
        ++s.latest.count;
      }
      s.arrived.notify_all();
    }
    dds_return_loan(reader, samples, 1);
  }
}

DdsRobotEndpoint::DdsRobotEndpoint(DdsConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  Impl& s = *impl_;
  validate(s.config);
  s.participant = std::make_unique<detail::DdsParticipant>(s.config, "dds robot", s.config.robot_node_name);
  detail::DdsParticipant& p = *s.participant;
  s.state_writer = p.writer(&sensor_msgs_msg_dds__JointState__desc, s.config.state_topic, s.config.qos);
  dds_listener_t* listener = dds_create_listener(&s);
  dds_lset_data_available(listener, &Impl::on_command);
  try {
    s.command_reader = p.reader(&baxter_core_msgs_msg_dds__JointCommand__desc, s.config.command_topic, s.config.qos, listener);
    // Heard whether or not the config asks the controller side to send it: the robot decides.
    if (!s.config.gravity_suppression_topic.empty()) {
      dds_lset_data_available(listener, &Impl::on_suppression);
      s.suppression_reader = p.reader(&std_msgs_msg_dds__Empty__desc, s.config.gravity_suppression_topic,
                                      {DdsQos::Reliability::kBestEffort, DdsQos::Durability::kVolatile, 1}, listener);
    }
  } catch (...) {
    dds_delete_listener(listener);
    throw;
  }
  dds_delete_listener(listener);
}

// Deleting the participant first waits for a running listener, which uses the mutex.
DdsRobotEndpoint::~DdsRobotEndpoint() { impl_->participant.reset(); }

bool DdsRobotEndpoint::gravity_suppressed(double within_s, std::uint64_t* received) const {
  std::lock_guard lock(impl_->mutex);
  if (received != nullptr) *received = impl_->suppressions;
  return impl_->suppressions > 0 &&
         std::chrono::steady_clock::now() - impl_->last_suppression <= std::chrono::duration<double>(within_s);
}

void DdsRobotEndpoint::publish(const JointState& state) {
  const std::size_t dof = impl_->config.joint_names.size();
  JointStateMessage message;
  const double sec = std::floor(state.stamp_s);
  message.stamp_sec = static_cast<std::int32_t>(sec);
  message.stamp_nanosec = std::min(static_cast<std::uint32_t>(std::llround((state.stamp_s - sec) * 1e9)), 999'999'999u);
  message.name = impl_->config.joint_names;
  message.position.assign(state.position_rad.begin(), state.position_rad.begin() + dof);
  message.velocity.assign(state.velocity_rad_s.begin(), state.velocity_rad_s.begin() + dof);
  message.effort.assign(state.effort_nm.begin(), state.effort_nm.begin() + dof);
  publish(message);
}

void DdsRobotEndpoint::publish(const JointStateMessage& message) {
  std::vector<char*> names;
  names.reserve(message.name.size());
  for (const std::string& name : message.name) names.push_back(const_cast<char*>(name.c_str()));
  sensor_msgs_msg_dds__JointState_ sample{};
  sample.header.stamp.sec = message.stamp_sec;
  sample.header.stamp.nanosec = message.stamp_nanosec;
  sample.header.frame_id = const_cast<char*>(message.frame_id.c_str());
  const auto n = static_cast<std::uint32_t>(names.size());
  sample.name = {n, n, names.data(), false};
  sample.position = view(message.position);
  sample.velocity = view(message.velocity);
  sample.effort = view(message.effort);
  detail::checked(dds_write(impl_->state_writer, &sample), "dds robot: write state");
}

bool DdsRobotEndpoint::latest_command(ReceivedCommand& out) const {
  std::lock_guard lock(impl_->mutex);
  if (impl_->latest.count == 0) return false;
  out = impl_->latest;
  return true;
}

bool DdsRobotEndpoint::wait_for_command(std::uint64_t after_count, double timeout_s, ReceivedCommand& out) const {
  std::unique_lock lock(impl_->mutex);
  if (!impl_->arrived.wait_for(lock, std::chrono::duration<double>(timeout_s),
                               [&] { return impl_->latest.count > after_count; }))
    return false;
  out = impl_->latest;
  return true;
}

bool DdsRobotEndpoint::wait_for_peer(double timeout_s) const {
  return detail::wait_matched(impl_->state_writer, impl_->command_reader, timeout_s);
}

}  // namespace purkinje::hal
