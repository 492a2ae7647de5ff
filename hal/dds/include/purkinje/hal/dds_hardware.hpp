// The Cyclone DDS backend: state from sensor_msgs/JointState, commands out as
// baxter_core_msgs/JointCommand, wire-compatible with ROS 2 (rmw_cyclonedds).
// Threads: a reader thread turns samples into a fixed-size JointState (joints matched by
// name) and stores it into a latest-value box; read() only loads it. write() only pushes
// into a ring that a publisher thread drains. The RT thread never touches DDS.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "purkinje/hal/dds_config.hpp"
#include "purkinje/hal_api/hardware_interface.hpp"

namespace purkinje::hal {

// Off-RT snapshot; each field is counted on its own thread, so the set is not atomic.
struct DdsCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_size = 0;           // position/velocity/effort not one per name
  std::uint64_t rejected_missing_joint = 0;  // a configured joint absent from the sample
  std::uint64_t rejected_non_finite = 0;     // NaN or infinity in a configured joint
  std::uint64_t rejected_old_stamp = 0;      // stamp not newer than the last accepted one
  std::uint64_t unknown_names = 0;           // names ignored (not configured), per name
  std::uint64_t stale_reads = 0;             // read() calls that returned stale state
  std::uint64_t stale_episodes = 0;          // fresh -> stale transitions
  std::uint64_t commands_dropped = 0;        // command ring full at write()
  std::uint64_t commands_published = 0;
  std::uint64_t commands_superseded = 0;     // replaced by a newer one before publishing
  std::uint64_t publish_errors = 0;
  std::uint64_t rejected_other_writer = 0;   // samples of a second live writer (read() then fails)
  std::uint64_t writer_changes = 0;          // a new writer took over while state was stale
  std::uint64_t state_writers = 0;           // writers matched on the state topic now
  std::uint64_t gravity_suppressions = 0;    // std_msgs/Empty sent to suppress gravity compensation
  std::uint64_t live_published = 0;          // live-plot samples written
};

class DdsHardware final : public HardwareInterface {
 public:
  static constexpr const char* kNoStateMessage = "dds hardware: no state received yet";
  static constexpr const char* kStaleStateMessage = "dds hardware: stale state";
  static constexpr const char* kSecondWriterMessage =
      "dds hardware: a second writer publishes the state topic (two robots on one domain?)";

  // Off-RT. Throws ConfigError on a bad config and DdsError when
  // DDS entities cannot be created.
  explicit DdsHardware(DdsConfig config);
  ~DdsHardware() override;
  DdsHardware(const DdsHardware&) = delete;
  DdsHardware& operator=(const DdsHardware&) = delete;

  const char* name() const noexcept override { return "dds"; }
  std::size_t dof() const noexcept override;
  std::vector<std::string> joint_names() const override;
  JointVector effort_limit_nm() const noexcept override;
  bool supports(CommandMode mode) const noexcept override;
  bool steps_time() const noexcept override { return false; }

  // RT. Status::stale(kNoStateMessage) before the first good sample;
  // Status::stale(kStaleStateMessage) after stale_after_ticks consecutive reads without a
  // fresh one (the state then holds the last good values). A fresh sample clears it.
  // The state's writer is the first one heard; another may take over only while state is
  // stale (a restarted robot). A sample of a second writer while the first is fresh is
  // dropped and, from then on, read() fails with kSecondWriterMessage: the loop stops and
  // nothing more is commanded, so neither robot is driven from the other's state.
  Status read(JointState& state) noexcept override;
  // RT. Fails on a mode not offered, a dof not the backend's or a non-finite value;
  // torques are clamped to the effort limits; kNone sends nothing.
  Status write(const JointCommand& command) noexcept override;

  // Off-RT.
  DdsCounters counters() const noexcept;
  // Waits until a state sample has been accepted; false on timeout.
  bool wait_for_state(double timeout_s) const;
  // Waits until a robot endpoint matched both topics; false on timeout.
  bool wait_for_peer(double timeout_s) const;
  // Off-RT, one thread at a time: writes the live-plot topics (no-op without a prefix).
  void publish_live(const JointVector& tracking_error_rad, const JointCommand& command);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace purkinje::hal
