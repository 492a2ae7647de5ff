// Broken plugins loaded while a loop runs on its own thread: the load fails with a clear
// error off-RT, and the running loop's controller is untouched, ticking on.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "switch_test_controllers.hpp"

namespace purkinje {
namespace {

const std::string kBadDir = PURKINJE_TEST_BAD_PLUGIN_DIR;
constexpr double kRateHz = 1000.0;

class TickCounter final : public TickObserver {
 public:
  void on_tick(const TickRecord&) noexcept override { ticks.fetch_add(1, std::memory_order_relaxed); }
  std::atomic<std::uint64_t> ticks{0};
};

// A bound that only decides failure; nothing here measures how long anything takes.
bool ticks_reach(const TickCounter& counter, std::uint64_t target) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (counter.ticks.load(std::memory_order_relaxed) < target) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

template <class F>
std::string plugin_error(F&& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no PluginError thrown";
  return {};
}

TEST(LoadWhileRunning, AThrowingConfigureAndAWrongAbiLeaveTheRunningControllerAlone) {
  hal::MockHardware hw(2, {"a", "b"}, JointVector{10.0, 10.0}, true);
  test::ConstantTorque running("running", 0.5);
  TickCounter counter;
  // Overrun faults off: a loaded CI machine must not hand the controller over mid-test.
  ControlLoop loop(hw, {kRateHz, ClockMode::kWallClock, 0});
  loop.set_observer(&counter);
  ASSERT_TRUE(loop.set_controller(&running));
  ControllerManager manager(loop);
  manager.add("running", running);
  ControllerConfig config;
  config.dof = 2;
  config.period_s = 1.0 / kRateHz;
  config.joint_names = {"a", "b"};
  config.effort_limit_nm = {10.0, 10.0};
  manager.set_loader([&config](const std::string& path) {
    LoadedController loaded = LoadedController::load(path, {});
    loaded.configure(config);
    return loaded;
  });

  Status result = Status::error("loop thread did not finish");
  std::thread rt([&] { result = loop.run_ticks(1'000'000); });
  ASSERT_TRUE(ticks_reach(counter, 20));

  const std::string abi = plugin_error([&] { manager.load(kBadDir + "/libpurkinje_bad_abi.so"); });
  EXPECT_NE(abi.find("plugin ABI version 7, this purkinje expects " + std::to_string(kControllerAbiVersion)),
            std::string::npos)
      << abi;
  const std::string configure = plugin_error([&] { manager.load(kBadDir + "/libpurkinje_throwing.so"); });
  EXPECT_NE(configure.find("configure failed: gain table is empty"), std::string::npos) << configure;

  const std::uint64_t after_loads = counter.ticks.load();
  const bool ticked_on = ticks_reach(counter, after_loads + 20);
  loop.request_stop();
  rt.join();
  ASSERT_TRUE(ticked_on);
  ASSERT_TRUE(result) << result.message;

  const ControllerManager::Snapshot snap = manager.snapshot();
  EXPECT_EQ(snap.active, "running");
  ASSERT_EQ(snap.loaded.size(), 1u);
  EXPECT_TRUE(snap.events.empty());
  EXPECT_EQ(running.activations, 1);
  EXPECT_EQ(running.deactivations, 0);
  EXPECT_EQ(static_cast<std::uint64_t>(running.updates), counter.ticks.load());
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.5);
}

}  // namespace
}  // namespace purkinje
