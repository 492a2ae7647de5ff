// Latching the emergency stop and holding after it allocate nothing on the loop thread, with
// the real hold plugin in charge, a switch refused after it and the rate limiter armed.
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

TEST(EStopRtPath, LatchingAndHoldingAllocateNothing) {
  hal::MockHardware hw = test::make_baxter_mock();
  LoadedController hold = LoadedController::load("hold", {PURKINJE_TEST_PLUGIN_DIR});
  LoadedController position = LoadedController::load("position", {PURKINJE_TEST_PLUGIN_DIR});
  hold.configure(test::baxter_controller_config());
  position.configure(test::baxter_controller_config());
  ControlLoop loop(hw, {test::kBaxterRateHz, ClockMode::kLockstep});
  loop.set_command_guard({1000.0, true});
  ASSERT_TRUE(loop.set_controller(&hold.controller()));
  ASSERT_TRUE(loop.run_ticks(10));

  bool all_ok = true;
  std::uint64_t allocations = 0;
  {
    test::AllocationGuard guard;
    loop.request_estop();
    all_ok = all_ok && loop.run_ticks(20).is_ok();
    all_ok = all_ok && loop.request_switch(&position.controller()).is_ok();
    all_ok = all_ok && loop.run_ticks(20).is_ok();
    SwitchEvent e;
    while (loop.pop_event(e)) {
    }
    allocations = guard.allocations();
  }
  ASSERT_TRUE(all_ok);
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(loop.estopped());
  EXPECT_EQ(loop.estop_tick(), 10u);
  EXPECT_EQ(loop.active_controller(), nullptr);
}

}  // namespace
}  // namespace purkinje
