#include "purkinje/hal/dds_hardware.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>

#include <sys/prctl.h>

#include "baxter_core_msgs/msg/JointCommand.h"
#include "dds_entities.hpp"
#include "joint_state_matching.hpp"
#include "purkinje/lockfree/latest_value.hpp"
#include "purkinje/lockfree/spsc_ring.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "std_msgs/msg/Empty.h"
#include "std_msgs/msg/Float64MultiArray.h"

namespace purkinje::hal {
namespace {

// Deep enough for a publisher thread that wakes every 50 us to never fall behind a
// 1 kHz loop; a full ring drops (and counts) commands rather than blocking.
constexpr std::size_t kCommandRingCapacity = 64;
constexpr std::uint32_t kTakeBatch = 8;

// Release: a thread that sees a count also sees what was stored before it.
void count(std::atomic<std::uint64_t>& counter, std::uint64_t n = 1) noexcept {
  counter.fetch_add(n, std::memory_order_release);
}

}  // namespace

struct DdsHardware::Impl {
  explicit Impl(DdsConfig c) : config(std::move(c)) {}

  void receive_loop();
  void publish_loop();
  void take_samples();
  void publish(const JointCommand& command);

  void publish_suppression(std::chrono::steady_clock::time_point now);
  bool owner_may_change() const noexcept;

  DdsConfig config;
  std::unique_ptr<detail::DdsParticipant> participant;
  dds_entity_t state_reader = 0;
  dds_entity_t command_writer = 0;
  dds_entity_t suppression_writer = 0;
  dds_entity_t live_error_writer = 0;
  dds_entity_t live_command_writer = 0;
  dds_entity_t waitset = 0;
  dds_entity_t stop_condition = 0;

  LatestValue<JointState> latest;
  SpscRing<JointCommand, kCommandRingCapacity> commands;
  std::atomic<bool> running{true};
  std::thread receiver;
  std::thread publisher;

  // Reader thread's: the writer whose state is taken (0: none yet).
  double last_stamp_s = -std::numeric_limits<double>::infinity();
  dds_instance_handle_t state_writer = 0;
  // Set by read() (RT) for the reader thread: the owner is silent, a new writer may take over.
  std::atomic<bool> state_is_stale{true};
  // Set by the reader thread: a second live writer publishes the same state.
  std::atomic<bool> second_writer{false};
  // RT thread's.
  JointState last_good;
  bool have_state = false;
  std::uint32_t reads_without_fresh = 0;
  bool stale = false;
  // Publisher thread's: names point into config.joint_names, which outlives the thread.
  std::array<char*, kMaxJoints> wire_names{};
  std::array<double, kMaxJoints> wire_command{};
  bool last_published_torque = false;
  std::chrono::steady_clock::time_point next_suppression{};
  std::mutex live_mutex;  // publish_live may be called from any one thread at a time

  std::atomic<std::uint64_t> accepted{0}, rejected_size{0}, rejected_missing_joint{0}, rejected_non_finite{0},
      rejected_old_stamp{0}, unknown_names{0}, stale_reads{0}, stale_episodes{0}, commands_dropped{0},
      commands_published{0}, commands_superseded{0}, publish_errors{0}, rejected_other_writer{0}, writer_changes{0},
      gravity_suppressions{0}, live_published{0};
};

DdsHardware::DdsHardware(DdsConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  Impl& s = *impl_;
  validate(s.config);
  s.participant = std::make_unique<detail::DdsParticipant>(s.config, "dds hardware", s.config.node_name);
  detail::DdsParticipant& p = *s.participant;
  s.state_reader = p.reader(&sensor_msgs_msg_dds__JointState__desc, s.config.state_topic, s.config.qos);
  s.command_writer = p.writer(&baxter_core_msgs_msg_dds__JointCommand__desc, s.config.command_topic, s.config.qos);
  // Reliable, volatile, keep-last 1: what a default ROS 2 subscriber (reliable) matches.
  const DdsQos latest_only{DdsQos::Reliability::kReliable, DdsQos::Durability::kVolatile, 1};
  if (s.config.suppress_gravity_compensation)
    s.suppression_writer = p.writer(&std_msgs_msg_dds__Empty__desc, s.config.gravity_suppression_topic, latest_only);
  if (!s.config.live_topic_prefix.empty()) {
    s.live_error_writer =
        p.writer(&std_msgs_msg_dds__Float64MultiArray__desc, s.config.live_topic_prefix + "tracking_error_rad", latest_only);
    s.live_command_writer =
        p.writer(&std_msgs_msg_dds__Float64MultiArray__desc, s.config.live_topic_prefix + "command", latest_only);
  }

  const dds_entity_t participant = p.get();
  s.waitset = detail::checked(dds_create_waitset(participant), "dds hardware: waitset");
  const dds_entity_t data = detail::checked(dds_create_readcondition(s.state_reader, DDS_ANY_STATE),
                                            "dds hardware: read condition");
  s.stop_condition = detail::checked(dds_create_guardcondition(participant), "dds hardware: guard condition");
  detail::checked(dds_waitset_attach(s.waitset, data, 0), "dds hardware: waitset attach");
  detail::checked(dds_waitset_attach(s.waitset, s.stop_condition, 0), "dds hardware: waitset attach");

  for (std::size_t j = 0; j < s.config.joint_names.size(); ++j) s.wire_names[j] = s.config.joint_names[j].data();
  s.last_good.dof = s.config.joint_names.size();
  s.receiver = std::thread([&s] { s.receive_loop(); });
  s.publisher = std::thread([&s] { s.publish_loop(); });
}

DdsHardware::~DdsHardware() {
  impl_->running.store(false, std::memory_order_relaxed);
  dds_set_guardcondition(impl_->stop_condition, true);
  impl_->receiver.join();
  impl_->publisher.join();
  impl_->participant.reset();
}

void DdsHardware::Impl::receive_loop() {
  while (running.load(std::memory_order_relaxed)) {
    if (dds_waitset_wait(waitset, nullptr, 0, DDS_INFINITY) < 0) break;
    take_samples();
  }
}

void DdsHardware::Impl::take_samples() {
  void* samples[kTakeBatch] = {};
  dds_sample_info_t infos[kTakeBatch];
  for (;;) {
    const dds_return_t n = dds_take(state_reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n <= 0) return;
    for (dds_return_t k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const dds_instance_handle_t writer = infos[k].publication_handle;
      if (writer != state_writer) {
        if (!owner_may_change()) {
          // Two robots (or a robot and a replayed log) publish the same joints: never mix them.
          count(rejected_other_writer);
          second_writer.store(true, std::memory_order_release);
          continue;
        }
        if (state_writer != 0) count(writer_changes);
        state_writer = writer;
        last_stamp_s = -std::numeric_limits<double>::infinity();  // a restarted robot's clock
        // The owner is live from now: a second robot already publishing at start is caught
        // by its next sample, not only once the loop first reads.
        state_is_stale.store(false, std::memory_order_release);
      }
      const auto& sample = *static_cast<const sensor_msgs_msg_dds__JointState_*>(samples[k]);
      JointState state;
      const detail::MatchResult result = detail::match_joint_state(sample, config.joint_names, last_stamp_s, state);
      if (result.unknown_names > 0) count(unknown_names, result.unknown_names);
      switch (result.verdict) {
        case detail::SampleVerdict::kAccepted:
          last_stamp_s = state.stamp_s;
          latest.store(state);
          count(accepted);
          break;
        case detail::SampleVerdict::kWrongSize: count(rejected_size); break;
        case detail::SampleVerdict::kMissingJoint: count(rejected_missing_joint); break;
        case detail::SampleVerdict::kNonFinite: count(rejected_non_finite); break;
        case detail::SampleVerdict::kOldStamp: count(rejected_old_stamp); break;
      }
    }
    dds_return_loan(state_reader, samples, n);
  }
}

// A new writer takes over only while the loop reads stale state: the old one went quiet
// (a robot restarted). While the owner's state is fresh, another writer is a second robot.
bool DdsHardware::Impl::owner_may_change() const noexcept {
  return state_writer == 0 || state_is_stale.load(std::memory_order_acquire);
}

void DdsHardware::Impl::publish_suppression(std::chrono::steady_clock::time_point now) {
  if (suppression_writer == 0 || !last_published_torque || now < next_suppression) return;
  next_suppression = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(1.0 / config.gravity_suppression_rate_hz));
  std_msgs_msg_dds__Empty_ empty{};
  if (dds_write(suppression_writer, &empty) == DDS_RETCODE_OK)
    count(gravity_suppressions);
  else
    count(publish_errors);
}

void DdsHardware::Impl::publish_loop() {
  // The default 50 us timer slack would double the poll interval.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const auto poll_ns = static_cast<long>(std::llround(config.publish_poll_s * 1e9));
  const timespec poll{0, poll_ns};
  JointCommand command;
  while (running.load(std::memory_order_relaxed)) {
    bool have = false;
    while (commands.try_pop(command)) {
      if (have) count(commands_superseded);
      have = true;
    }
    if (have) publish(command);
    publish_suppression(std::chrono::steady_clock::now());
    nanosleep(&poll, nullptr);
  }
}

void DdsHardware::Impl::publish(const JointCommand& command) {
  const bool torque = command.mode == CommandMode::kTorque;
  last_published_torque = torque;
  const JointVector& values = torque ? command.torque_nm : command.position_rad;
  const auto dof = static_cast<std::uint32_t>(command.dof);
  std::copy_n(values.begin(), dof, wire_command.begin());
  baxter_core_msgs_msg_dds__JointCommand_ sample{};
  sample.mode = torque ? config.torque_mode_id : config.position_mode_id;
  sample.command._length = sample.command._maximum = dof;
  sample.command._buffer = wire_command.data();
  sample.names._length = sample.names._maximum = dof;
  sample.names._buffer = wire_names.data();
  if (dds_write(command_writer, &sample) == DDS_RETCODE_OK)
    count(commands_published);
  else
    count(publish_errors);
}

std::size_t DdsHardware::dof() const noexcept { return impl_->config.joint_names.size(); }

std::vector<std::string> DdsHardware::joint_names() const { return impl_->config.joint_names; }

JointVector DdsHardware::effort_limit_nm() const noexcept { return impl_->config.effort_limit_nm; }

bool DdsHardware::supports(CommandMode mode) const noexcept {
  if (mode == CommandMode::kNone) return false;
  const auto& modes = impl_->config.modes;
  return std::find(modes.begin(), modes.end(), mode) != modes.end();
}

Status DdsHardware::read(JointState& state) noexcept {
  Impl& s = *impl_;
  if (s.second_writer.load(std::memory_order_acquire)) {
    state = s.last_good;
    return Status::error(kSecondWriterMessage);
  }
  if (s.latest.load(s.last_good)) {
    s.have_state = true;
    s.reads_without_fresh = 0;
    s.stale = false;
  } else if (s.have_state && s.reads_without_fresh < s.config.stale_after_ticks) {
    ++s.reads_without_fresh;
  }
  state = s.last_good;
  if (!s.have_state) return Status::stale(kNoStateMessage);
  if (s.reads_without_fresh >= s.config.stale_after_ticks) {
    if (!s.stale) count(s.stale_episodes);
    s.stale = true;
    s.state_is_stale.store(true, std::memory_order_release);
    count(s.stale_reads);
    return Status::stale(kStaleStateMessage);
  }
  if (s.state_is_stale.load(std::memory_order_relaxed)) s.state_is_stale.store(false, std::memory_order_release);
  return Status::ok();
}

Status DdsHardware::write(const JointCommand& command) noexcept {
  Impl& s = *impl_;
  if (command.mode == CommandMode::kNone) return Status::ok();
  if (!supports(command.mode)) return Status::error("dds hardware: command mode not offered");
  if (command.dof != dof()) return Status::error("dds hardware: command dof differs from the backend's");
  JointCommand out = command;
  const std::size_t dof = command.dof;
  if (command.mode == CommandMode::kTorque) {
    for (std::size_t j = 0; j < dof; ++j) {
      if (!std::isfinite(out.torque_nm[j])) return Status::error("dds hardware: non-finite torque command");
      out.torque_nm[j] = std::clamp(out.torque_nm[j], -s.config.effort_limit_nm[j], s.config.effort_limit_nm[j]);
    }
  } else {
    for (std::size_t j = 0; j < dof; ++j)
      if (!std::isfinite(out.position_rad[j])) return Status::error("dds hardware: non-finite position command");
  }
  if (!s.commands.try_push(out)) count(s.commands_dropped);
  return Status::ok();
}

DdsCounters DdsHardware::counters() const noexcept {
  const Impl& s = *impl_;
  auto get = [](const std::atomic<std::uint64_t>& c) { return c.load(std::memory_order_acquire); };
  DdsCounters c;
  c.accepted = get(s.accepted);
  c.rejected_size = get(s.rejected_size);
  c.rejected_missing_joint = get(s.rejected_missing_joint);
  c.rejected_non_finite = get(s.rejected_non_finite);
  c.rejected_old_stamp = get(s.rejected_old_stamp);
  c.unknown_names = get(s.unknown_names);
  c.stale_reads = get(s.stale_reads);
  c.stale_episodes = get(s.stale_episodes);
  c.commands_dropped = get(s.commands_dropped);
  c.commands_published = get(s.commands_published);
  c.commands_superseded = get(s.commands_superseded);
  c.publish_errors = get(s.publish_errors);
  c.rejected_other_writer = get(s.rejected_other_writer);
  c.writer_changes = get(s.writer_changes);
  c.gravity_suppressions = get(s.gravity_suppressions);
  c.live_published = get(s.live_published);
  dds_subscription_matched_status_t matched{};
  if (dds_get_subscription_matched_status(s.state_reader, &matched) == DDS_RETCODE_OK)
    c.state_writers = matched.current_count;
  return c;
}

bool DdsHardware::wait_for_state(double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (impl_->accepted.load(std::memory_order_acquire) == 0) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void DdsHardware::publish_live(const JointVector& tracking_error_rad, const JointCommand& command) {
  Impl& s = *impl_;
  if (s.live_error_writer == 0) return;
  const auto dof = static_cast<std::uint32_t>(s.config.joint_names.size());
  std::lock_guard lock(s.live_mutex);
  char label[] = "joint";
  std_msgs_msg_dds__MultiArrayDimension_ dim{label, dof, dof};
  auto write = [&](dds_entity_t writer, const JointVector& values) {
    std_msgs_msg_dds__Float64MultiArray_ sample{};
    sample.layout.dim = {1, 1, &dim, false};
    sample.data = {dof, dof, const_cast<double*>(values.data()), false};
    if (dds_write(writer, &sample) == DDS_RETCODE_OK) count(s.live_published);
  };
  write(s.live_error_writer, tracking_error_rad);
  write(s.live_command_writer, command.mode == CommandMode::kTorque ? command.torque_nm : command.position_rad);
}

bool DdsHardware::wait_for_peer(double timeout_s) const {
  return detail::wait_matched(impl_->command_writer, impl_->state_reader, timeout_s);
}

}  // namespace purkinje::hal
