// The loop's hold on an arm that offers only torque (make_gravity_hold): the Simbody arm with its
// position mode hidden, a controller that faults on its first update, and the loop's hold in
// charge from the pose the arm was reset to, at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "config/arm_config_file.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/identified_chain.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje {
namespace {

const std::string kArm = std::string(PURKINJE_SOURCE_DIR) + "/config/arm/baxter_left.yaml";
constexpr double kHoldKpNmPerRad = 30.0;  // make_gravity_hold's PD, the `hold` controller's
constexpr double kRateHz = 500.0;
constexpr std::uint64_t kTicks = 750;  // 1.5 s: the springs' and the PD's transients are over

class TorqueOnly final : public HardwareInterface {
 public:
  explicit TorqueOnly(HardwareInterface& arm) : arm_(arm) {}
  const char* name() const noexcept override { return "torque-only"; }
  std::size_t dof() const noexcept override { return arm_.dof(); }
  std::vector<std::string> joint_names() const override { return arm_.joint_names(); }
  JointVector effort_limit_nm() const noexcept override { return arm_.effort_limit_nm(); }
  bool supports(CommandMode mode) const noexcept override { return mode == CommandMode::kTorque; }
  bool steps_time() const noexcept override { return arm_.steps_time(); }
  Status read(JointState& state) noexcept override { return arm_.read(state); }
  Status write(const JointCommand& command) noexcept override { return arm_.write(command); }

 private:
  HardwareInterface& arm_;
};

class NanAtOnce final : public Controller {
 public:
  const char* name() const noexcept override { return "nan"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }
  void configure(const ControllerConfig&) override {}
  Status activate(const JointState&, const JointCommand&) noexcept override { return Status::ok(); }
  Status update(const UpdateInput& in, JointCommand& command) noexcept override {
    command.mode = CommandMode::kTorque;
    command.dof = in.state->dof;
    command.torque_nm.fill(std::nan(""));
    return Status::ok();
  }
  void deactivate() noexcept override {}
  void cleanup() override {}
};

// Largest drift of any joint from q0 after the run, the loop holding by itself.
double held_drift_rad(const sim::ArmConfig& config, const JointVector& q0, TorqueHold* hold) {
  sim::SimbodyArm arm(config);
  arm.reset(q0);
  TorqueOnly torque_only(arm);
  NanAtOnce nan;
  ControlLoop loop(torque_only, {kRateHz, ClockMode::kLockstep});
  loop.set_torque_hold(hold);
  EXPECT_EQ(loop.set_hold_fallback(true).is_ok(), hold != nullptr);
  EXPECT_TRUE(loop.set_controller(&nan));
  loop.run_ticks(kTicks);  // without a hold the fault ends the run with the loop's zero torque
  if (hold != nullptr) {
    EXPECT_EQ(loop.ticks_done(), kTicks);
  }
  for (std::uint64_t k = loop.ticks_done(); k < kTicks; ++k) {  // zero torque, as the loop holds
    JointState s;
    arm.read(s);
    JointCommand zero;
    zero.mode = CommandMode::kTorque;
    zero.dof = arm.dof();
    arm.write(zero);
  }
  JointState end;
  arm.read(end);
  double drift = 0.0;
  for (std::size_t j = 0; j < arm.dof(); ++j) drift = std::max(drift, std::abs(end.position_rad[j] - q0[j]));
  return drift;
}

TEST(GravityHold, KeepsATorqueOnlyArmWhereTheFaultFoundItWhereZeroTorqueLetsItFall) {
  const sim::ArmConfig config = app::load_arm_config(kArm);
  // Arm forward, elbow bent: S1 carries the arm's weight.
  const JointVector q0{0.3, -0.4, 0.0, 0.9, 0.0, 0.6, 0.0};
  const sim::ArmModel model(sim::load_arm_chain(config), config.s1_assist, sim::arm_friction(config));
  const double sag_rad = std::abs(model.holding_torque_nm(q0)[1]) / kHoldKpNmPerRad;
  ASSERT_GT(sag_rad, 0.5);  // what a PD of the `hold` gains without gravity would sag by at S1

  auto hold = app::make_gravity_hold(config, false);
  ASSERT_NE(hold, nullptr);
  // The model is the simulated arm's own, so only the springs' transient remains.
  const double held_rad = held_drift_rad(config, q0, hold.get());
  const double fallen_rad = held_drift_rad(config, q0, nullptr);
  EXPECT_LT(held_rad, 0.02 * sag_rad) << "PD sag " << sag_rad << " rad";
  EXPECT_GT(fallen_rad, 0.5 * sag_rad) << "PD sag " << sag_rad << " rad";
  std::printf("gravity hold: drift %.2e rad; zero torque: %.3f rad; PD alone would sag %.3f rad\n", held_rad,
              fallen_rad, sag_rad);
}

// It runs in the loop's tick: closed and open loop, no allocation, and the torque it holds with
// at rest on the pose is the arm's holding torque there (the PD adds nothing at zero error).
TEST(GravityHold, IsTheHoldingTorqueAtRestAndAllocatesNothing) {
  const sim::ArmConfig config = app::load_arm_config(kArm);
  const JointVector q0{0.3, -0.4, 0.0, 0.9, 0.0, 0.6, 0.0};
  const sim::ArmModel model(sim::load_arm_chain(config), config.s1_assist, sim::arm_friction(config));
  auto hold = app::make_gravity_hold(config, false);
  auto pd_only = app::make_gravity_hold(config, true);
  JointState at_rest;
  at_rest.dof = 7;
  at_rest.position_rad = q0;
  JointVector closed{}, open{}, robot_compensates{};
  {
    test::AllocationGuard guard;
    hold->hold_torque_nm(q0, &at_rest, closed);
    hold->hold_torque_nm(q0, nullptr, open);
    pd_only->hold_torque_nm(q0, &at_rest, robot_compensates);
    EXPECT_EQ(guard.allocations(), 0u);
  }
  const JointVector expected = model.holding_torque_nm(q0);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(closed[j], expected[j]) << j;
    EXPECT_DOUBLE_EQ(open[j], expected[j]) << j;
    EXPECT_EQ(robot_compensates[j], 0.0) << j;
  }
}

}  // namespace
}  // namespace purkinje
