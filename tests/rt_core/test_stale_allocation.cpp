// Stale-state episodes (suspend, hold, re-activate) allocate nothing on the loop thread,
// with the real hold plugin in charge and the rate limiter armed.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "baxter_mock.hpp"
#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"

namespace purkinje {
namespace {

TEST(StaleRtPath, TenStaleEpisodesAllocateNothing) {
  hal::MockHardware hw = test::make_baxter_mock();
  LoadedController hold = LoadedController::load("hold", {PURKINJE_TEST_PLUGIN_DIR});
  hold.configure(test::baxter_controller_config());
  ControlLoop loop(hw, {test::kBaxterRateHz, ClockMode::kLockstep});
  loop.set_command_guard({1000.0, true});
  ASSERT_TRUE(loop.set_fallback(&hold.controller()));
  ASSERT_TRUE(loop.set_controller(&hold.controller()));

  constexpr int kEpisodes = 10;
  bool all_ok = true;
  int events = 0;
  std::uint64_t allocations = 0;
  {
    test::AllocationGuard guard;
    for (int episode = 0; episode < kEpisodes; ++episode) {
      all_ok = all_ok && loop.run_ticks(20).is_ok();
      hw.set_stale(true);
      all_ok = all_ok && loop.run_ticks(5).is_ok();
      hw.set_stale(false);
      SwitchEvent e;
      while (loop.pop_event(e)) ++events;
    }
    all_ok = all_ok && loop.run_ticks(1).is_ok();
    SwitchEvent e;
    while (loop.pop_event(e)) ++events;
    allocations = guard.allocations();
  }
  ASSERT_TRUE(all_ok);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(events, 2 * kEpisodes);  // one stale_state and one state_restored each
  EXPECT_EQ(loop.stale_ticks(), 5u * kEpisodes);
  EXPECT_EQ(loop.active_controller(), &hold.controller());
}

}  // namespace
}  // namespace purkinje
