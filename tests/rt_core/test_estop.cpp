// The emergency stop: the loop latches into its own hold at the next tick, from the position
// the arm is at then, and no switch, fault hand-over or set_controller brings a controller
// back; over the control channel, `estop` says when it latched.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "switch_test_controllers.hpp"
#include "two_joint_mock.hpp"

namespace purkinje {
namespace {

using test::ConstantTorque;

using test::at;
using test::kEffortLimitNm;
using test::kPeriodS;
using test::kRateHz;
using test::make_mock;

TEST(EStop, LatchesAtTheNextTickIntoAPositionHoldWhereTheArmIsThen) {
  auto hw = make_mock();
  hw.set_state(at(0.3, -0.6));
  ConstantTorque a("a", 1.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(5));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);

  loop.request_estop();
  EXPECT_FALSE(loop.estopped());  // nothing happens off the loop's thread
  hw.set_state(at(0.4, -0.5));
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_TRUE(loop.estopped());
  EXPECT_EQ(loop.estop_tick(), 5u);  // the first tick after the request
  EXPECT_EQ(a.updates, 5);           // not one update after it
  EXPECT_EQ(a.deactivations, 1);
  EXPECT_EQ(loop.active_controller(), nullptr);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.4);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.5);

  // The hold stays where it latched, wherever the arm is pushed afterwards.
  hw.set_state(at(0.9, 0.9));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_EQ(hw.last_command().position_rad[0], 0.4);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.5);
}

TEST(EStop, NoSwitchFallbackOrSetControllerEndsIt) {
  auto hw = make_mock();
  hw.set_state(at(0.1, 0.2));
  ConstantTorque a("a", 1.0), b("b", 2.0), fallback("fallback", 0.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_fallback(&fallback));
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  loop.request_estop();
  ASSERT_TRUE(loop.run_ticks(1));
  ASSERT_TRUE(loop.estopped());

  ASSERT_TRUE(loop.request_switch(&b));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_FALSE(loop.switch_pending());  // the request is consumed, refused
  SwitchEvent e;
  bool refused = false;
  while (loop.pop_event(e)) refused = refused || (e.kind == SwitchKind::kActivateFailed && std::string(e.to) == "b");
  EXPECT_TRUE(refused);

  ASSERT_TRUE(loop.set_controller(&b));  // what the app does between trials
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_EQ(b.activations, 0);
  EXPECT_EQ(b.updates, 0);
  EXPECT_EQ(fallback.activations, 0);
  EXPECT_EQ(a.updates, 2);
  EXPECT_EQ(loop.active_controller(), nullptr);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.1);
  EXPECT_EQ(hw.last_command().position_rad[1], 0.2);
}

TEST(EStop, ATorqueOnlyArmGetsZeroTorque) {
  auto hw = make_mock({CommandMode::kTorque});
  hw.set_state(at(0.1, 0.2));
  ConstantTorque a("a", 3.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_EQ(hw.last_command().torque_nm[0], 3.0);
  loop.request_estop();
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.0);
  EXPECT_EQ(hw.last_command().torque_nm[1], 0.0);
}

TEST(EStop, WhileTheStateIsStaleItHoldsTheLastGoodPosition) {
  auto hw = make_mock();
  hw.set_state(at(0.3, -0.6));
  ConstantTorque a("a", 1.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  hw.set_stale(true);
  loop.request_estop();
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_TRUE(loop.estopped());
  hw.set_stale(false);
  hw.set_state(at(0.5, 0.5));
  ASSERT_TRUE(loop.run_ticks(2));  // fresh state again: still held, the controller not back
  EXPECT_EQ(a.updates, 2);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.3);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.6);
}

class EStopChannel : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir_template[] = "/tmp/purkinje_estop_XXXXXX";
    ASSERT_NE(::mkdtemp(dir_template), nullptr);
    dir_ = dir_template;
    socket_ = dir_ + "/" + kControlSocketName;
    hw_.set_state(at(0.3, -0.6));
    ASSERT_TRUE(loop_.set_controller(&a_));
    manager_.add("a", a_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  hal::MockHardware hw_ = make_mock();
  ConstantTorque a_{"a", 1.0};
  ControlLoop loop_{hw_, {kRateHz, ClockMode::kLockstep}};
  ControllerManager manager_{loop_};
  std::string dir_, socket_;
};

TEST_F(EStopChannel, BetweenRunsTheRequestWaitsForTheNextTick) {
  ControlChannel channel(manager_, socket_, &loop_);
  EXPECT_EQ(control_request(socket_, "estop"), "{\"ok\":true,\"estop\":\"pending\"}");
  ASSERT_TRUE(loop_.run_ticks(1));
  EXPECT_TRUE(loop_.estopped());
  EXPECT_EQ(a_.updates, 0);  // the request came before the first tick: not one torque command
  EXPECT_EQ(control_request(socket_, "estop"), "{\"ok\":true,\"estop\":\"latched\",\"tick\":0}");
}

TEST_F(EStopChannel, WhileTheLoopRunsItSaysTheTickItLatched) {
  ControlChannel channel(manager_, socket_, &loop_);
  std::atomic<bool> ran{false};
  // Lockstep on the mock runs as fast as it can: the bound only ends the test if estop failed.
  std::thread runner([&] {
    ran = loop_.run_ticks(50'000'000).is_ok();
  });
  LoopStatus status;
  while (!loop_.load_status(status)) std::this_thread::yield();  // the loop is ticking
  const std::string reply = control_request(socket_, "estop");
  loop_.request_stop();
  runner.join();
  ASSERT_TRUE(ran);
  ASSERT_TRUE(loop_.estopped());
  EXPECT_EQ(reply, "{\"ok\":true,\"estop\":\"latched\",\"tick\":" + std::to_string(loop_.estop_tick()) + "}");
  EXPECT_EQ(static_cast<std::uint64_t>(a_.updates), loop_.estop_tick());
  EXPECT_EQ(hw_.last_command().mode, CommandMode::kPosition);
}

TEST_F(EStopChannel, AChannelWithoutALoopRefusesIt) {
  ControlChannel channel(manager_, socket_);
  EXPECT_EQ(control_request(socket_, "estop"), "{\"ok\":false,\"error\":\"estop: this channel has no loop to stop\"}");
  EXPECT_EQ(control_request(socket_, "estop now"),
            "{\"ok\":false,\"error\":\"unknown request 'estop now': expected status, stop, estop, switch NAME or load PATH\"}");
}

}  // namespace
}  // namespace purkinje
