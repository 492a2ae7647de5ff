// examples/pd_gravity, built out of tree against the installed SDK and installed into the
// plugin folder, is found there, loads, and takes over a running loop from the installed
// hold plugin with the torques its model gives.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"

namespace purkinje {
namespace {

const std::string kPluginDir = PURKINJE_SDK_PLUGIN_DIR;
constexpr double kRateHz = 1000.0;
constexpr double kEffortLimitNm = 10.0;
const JointVector kStartRad = {0.4, -1.1};
// The reference leads the arm by a fixed offset and moves, so P, D and gravity all act.
const JointVector kLeadRad = {0.05, -0.02};
const JointVector kRefVelocityRadS = {0.1, 0.0};

struct Leading final : ReferenceSource {
  void sample(std::uint64_t, JointReference& out) noexcept override {
    out = JointReference{};
    out.dof = 2;
    for (std::size_t j = 0; j < 2; ++j) {
      out.position_rad[j] = kStartRad[j] + kLeadRad[j];
      out.velocity_rad_s[j] = kRefVelocityRadS[j];
    }
  }
};

// Every command, into memory sized beforehand; a tick count other threads may read.
class CommandLog final : public TickObserver {
 public:
  CommandLog() { commands.reserve(100'000); }
  void on_tick(const TickRecord& r) noexcept override {
    if (commands.size() < commands.capacity()) commands.push_back(r.command);
    ticks.fetch_add(1, std::memory_order_release);
  }
  std::vector<JointCommand> commands;
  std::atomic<std::uint64_t> ticks{0};
};

// A bound that only decides failure.
template <class Predicate>
bool eventually(Predicate predicate) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

ControllerConfig two_joints() {
  ControllerConfig config;
  config.dof = 2;
  config.period_s = 1.0 / kRateHz;
  config.joint_names = {"shoulder", "elbow"};
  config.effort_limit_nm = {kEffortLimitNm, kEffortLimitNm};
  config.params = ParameterSet("pd_gravity");
  config.params.set_numbers("kp", {20.0, 10.0});
  config.params.set_numbers("kd", {1.0, 0.5});
  config.params.set_numbers("gravity_constant_nm", {0.5, -0.25});
  config.params.set_numbers("gravity_cosine_nm", {3.0, 1.5});
  return config;
}

TEST(InstalledSdk, ThePluginFolderListsTheExampleBesideTheProjectsOwn) {
  bool hold = false, example = false;
  for (const PluginInfo& info : discover_plugins({kPluginDir})) {
    EXPECT_TRUE(info.error.empty()) << info.path << ": " << info.error;
    hold |= info.name == "hold";
    if (info.name == "pd_gravity") {
      example = true;
      EXPECT_EQ(info.abi_version, kControllerAbiVersion);
    }
  }
  EXPECT_TRUE(hold);
  EXPECT_TRUE(example);
}

TEST(InstalledSdk, TheExampleTakesOverARunningLoopWithItsModelsTorques) {
  LoadedController hold = LoadedController::load("hold", {kPluginDir});
  LoadedController pd = LoadedController::load("pd_gravity", {kPluginDir});
  ControllerConfig config = two_joints();
  hold.configure(config);
  pd.configure(config);
  EXPECT_TRUE(config.params.untaken().empty());

  hal::MockHardware hw(2, config.joint_names, {kEffortLimitNm, kEffortLimitNm}, true,
                       {CommandMode::kPosition, CommandMode::kTorque}, 1.0 / kRateHz);
  JointState start;
  start.position_rad = kStartRad;
  hw.set_state(start);  // torque commands leave the mock's position and velocity alone
  Leading reference;
  CommandLog log;
  // Overrun faults off: a loaded CI machine must not hand the controller over mid-test.
  ControlLoop loop(hw, {kRateHz, ClockMode::kWallClock, 0});
  loop.set_reference(&reference);
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_fallback(&hold.controller()));
  ASSERT_TRUE(loop.set_controller(&hold.controller()));

  Status result = Status::error("loop thread did not finish");
  std::thread rt([&] { result = loop.run_ticks(~0ull); });
  const bool started = eventually([&] { return log.ticks.load(std::memory_order_acquire) >= 20; });
  const bool requested = started && loop.request_switch(&pd.controller()).is_ok();
  const bool switched = requested && eventually([&] { return !loop.switch_pending(); });
  const std::uint64_t at_switch = log.ticks.load(std::memory_order_acquire);
  const bool ran_on = switched && eventually([&] { return log.ticks.load(std::memory_order_acquire) >= at_switch + 50; });
  loop.request_stop();
  rt.join();
  ASSERT_TRUE(started && requested && switched && ran_on);
  ASSERT_TRUE(result) << result.message;

  EXPECT_EQ(loop.active_controller(), &pd.controller());
  SwitchEvent event;
  ASSERT_TRUE(loop.pop_event(event));
  EXPECT_EQ(event.kind, SwitchKind::kSwitched);
  EXPECT_STREQ(event.from, "hold");
  EXPECT_STREQ(event.to, "pd_gravity");
  while (loop.pop_event(event)) ADD_FAILURE() << "unexpected event " << to_string(event.kind) << " from " << event.from
                                              << " to " << event.to << ": " << event.detail;

  for (const JointCommand& c : log.commands)
    for (std::size_t j = 0; j < 2; ++j) ASSERT_TRUE(std::isfinite(c.torque_nm[j]));
  // hold latched the start and the arm never moved: zero torque until the switch.
  EXPECT_EQ(log.commands.front().torque_nm[0], 0.0);
  // tau = kp lead + kd qdot_ref + c + a cos(q) at the still start position.
  const JointCommand& last = hw.last_command();
  EXPECT_EQ(last.mode, CommandMode::kTorque);
  const double lead0_rad = (kStartRad[0] + kLeadRad[0]) - kStartRad[0];  // as the loop's doubles have it
  const double lead1_rad = (kStartRad[1] + kLeadRad[1]) - kStartRad[1];
  EXPECT_DOUBLE_EQ(last.torque_nm[0], 20.0 * lead0_rad + 1.0 * 0.1 + 0.5 + 3.0 * std::cos(0.4));
  EXPECT_DOUBLE_EQ(last.torque_nm[1], 10.0 * lead1_rad + 0.5 * 0.0 - 0.25 + 1.5 * std::cos(-1.1));
}

}  // namespace
}  // namespace purkinje
