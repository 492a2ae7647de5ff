// The live-plot topics cost the RT thread a copy into a ring every few ticks and nothing else:
// no allocation on the loop thread, and a subscriber receives the tracking error and command.
// Domain 189 is this file's; Cyclone is bound to lo.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "alloc_guard.hpp"
#include "run/live_topics.hpp"
#include "purkinje/hal/dds_hardware.hpp"

namespace {

using purkinje::test::AllocationGuard;

TEST(LiveTopics, TheRtSideAllocatesNothingAndEveryTenthTickIsPublished) {
  purkinje::hal::DdsConfig config;
  config.domain_id = 189;
  config.joint_names = {"a", "b"};
  config.effort_limit_nm = {10.0, 10.0};
  config.live_topic_prefix = "rt/purkinje/";
  purkinje::hal::DdsHardware dds(config);
  constexpr double kLoopHz = 500.0, kLiveHz = 50.0;  // one tick in ten
  purkinje::app::LiveTopics live(dds, nullptr, kLoopHz, kLiveHz);
  purkinje::TickRecord record;
  record.state.dof = 2;
  record.reference.dof = 2;
  record.reference.position_rad = {0.5, -0.25};
  record.command.mode = purkinje::CommandMode::kPosition;
  record.command.dof = 2;
  std::uint64_t allocations = 0;
  {
    AllocationGuard guard;
    for (int tick = 0; tick < 100; ++tick) live.on_tick(record);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  // Ten samples, two topics each, published off the RT thread (bound decides failure only).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (dds.counters().live_published < 20 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(dds.counters().live_published, 20u);
  EXPECT_EQ(live.dropped(), 0u);
}

}  // namespace
