// The RT path allocates nothing: loop + each shipped plugin but the cerebellum (through the
// loader) + mock backend, with the telemetry ring and logger thread running.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <new>
#include <ostream>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "baxter_mock.hpp"
#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "purkinje/services/telemetry_logger.hpp"

namespace purkinje {
namespace {

using test::AllocationGuard;

// Keeps the optimiser from deleting an allocation whose result is unused.
template <class T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationGuard, CountsNewOnThisThread) {
  AllocationGuard guard;
  auto* v = new std::vector<double>(100);
  escape(v);
  delete v;
  EXPECT_EQ(guard.allocations(), 2u);  // the vector object and its storage
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(AllocationGuard, CountsMallocOnThisThread) {
  AllocationGuard guard;
  void* p = std::malloc(64);
  escape(p);
  std::free(p);
  EXPECT_EQ(guard.allocations(), 1u);
}
#endif

TEST(AllocationGuard, IgnoresOtherThreads) {
  std::atomic<bool> go{false};
  std::atomic<bool> done{false};
  std::thread other([&] {
    while (!go.load()) {
    }
    auto* v = new std::vector<int>(10);
    escape(v);
    delete v;
    done.store(true);
  });
  {
    AllocationGuard guard;
    go.store(true);
    while (!done.load()) {
    }
    EXPECT_EQ(guard.allocations(), 0u);
  }
  other.join();
}

// The all-threads count sees what the per-thread one leaves out.
TEST(AllocationGuard, AllThreadsCountsOtherThreads) {
  AllocationGuard guard;
  std::thread other([] {
    auto* v = new std::vector<int>(10);
    escape(v);
    delete v;
  });
  other.join();
  EXPECT_GE(guard.allocations_all_threads(), 2u);  // the vector and its storage, plus the thread's own
}

// Each shipped controller but the cerebellum (its own test runs it at full size), by name,
// and the interface it claims.
struct Plugin {
  const char* name;
  CommandMode mode;
};
void PrintTo(const Plugin& p, std::ostream* os) { *os << p.name; }

class RtPath : public ::testing::TestWithParam<Plugin> {};

TEST_P(RtPath, LoopWithPluginAndLoggerAllocatesNothing) {
  constexpr std::uint64_t kTicks = 5000;
  hal::MockHardware hw = test::make_baxter_mock();
  JointState start;
  start.position_rad = {0.1, -0.5, 0.0, 1.2, 0.0, 0.6, 0.0};
  start.velocity_rad_s = {0.2, 0.0, 0.0, 0.0, 0.0, 0.0, -0.3};
  hw.set_state(start);

  LoadedController plugin = LoadedController::load(GetParam().name, {PURKINJE_TEST_PLUGIN_DIR});
  plugin.configure(test::baxter_controller_config());

  auto ring = std::make_unique<TelemetryRing>();
  const std::string csv = (std::filesystem::temp_directory_path() /
                           ("purkinje_rt_alloc_" + std::to_string(::getpid()) + ".csv")).string();
  TelemetryLogger logger(*ring, csv, test::kBaxterJoints);
  logger.start();

  ControlLoop loop(hw, {test::kBaxterRateHz, ClockMode::kLockstep});
  loop.set_telemetry(ring.get());
  ASSERT_TRUE(loop.set_controller(&plugin.controller()));

  std::uint64_t allocations = 0;
  Status status;
  {
    AllocationGuard guard;
    status = loop.run_ticks(kTicks);  // includes the activation on the first tick
    allocations = guard.allocations();
  }
  ASSERT_TRUE(status) << status.message;
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(loop.ticks_done(), kTicks);
  EXPECT_EQ(hw.last_command().mode, GetParam().mode);

  logger.stop();
  EXPECT_EQ(loop.telemetry_dropped(), 0u);  // 5000 rows fit the ring whatever the logger does
  EXPECT_EQ(logger.rows_written(), kTicks);
  std::filesystem::remove(csv);
}

INSTANTIATE_TEST_SUITE_P(Shipped, RtPath,
                         ::testing::Values(Plugin{"hold", CommandMode::kTorque}, Plugin{"position", CommandMode::kPosition},
                                           Plugin{"factory", CommandMode::kPosition}),
                         [](const ::testing::TestParamInfo<Plugin>& info) { return std::string(info.param.name); });

// The control for the test above: an allocation inside a tick is seen.
TEST(RtPathControl, AllocationInsideATickIsCaught) {
  struct Allocating final : TickObserver {
    void on_tick(const TickRecord&) noexcept override {
      auto* p = new (std::nothrow) double[4];
      escape(p);
      delete[] p;
    }
  } allocating;
  hal::MockHardware hw(2, {"a", "b"}, JointVector{}, true, {CommandMode::kTorque}, 0.002);
  ControlLoop loop(hw, {500.0, ClockMode::kLockstep});
  loop.set_observer(&allocating);
  AllocationGuard guard;
  ASSERT_TRUE(loop.run_ticks(10));
  EXPECT_EQ(guard.allocations(), 10u);
}

TEST(RtPathControl, WallClockLoopAllocatesNothing) {
  hal::MockHardware hw(2, {"a", "b"}, JointVector{}, false, {CommandMode::kPosition}, 0.002);
  ControlLoop loop(hw, {500.0, ClockMode::kWallClock});
  AllocationGuard guard;
  ASSERT_TRUE(loop.run_ticks(20));
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace purkinje
