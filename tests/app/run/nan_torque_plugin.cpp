// A torque plugin that behaves (zero torque) for kGoodUpdates updates after each activation,
// then outputs NaN: the loop must hand the arm to the fallback in that tick.
#include <limits>

#include "purkinje/plugin_api/controller_interface.hpp"

namespace {

constexpr int kGoodUpdates = 100;  // 0.2 s at 500 Hz: long enough for a switch to report success

class NanTorque final : public purkinje::Controller {
 public:
  const char* name() const noexcept override { return "nan_torque"; }
  purkinje::CommandMode claimed_interface() const noexcept override { return purkinje::CommandMode::kTorque; }
  void configure(const purkinje::ControllerConfig&) override {}
  purkinje::Status activate(const purkinje::JointState&, const purkinje::JointCommand&) noexcept override {
    updates_ = 0;
    return purkinje::Status::ok();
  }
  purkinje::Status update(const purkinje::UpdateInput& in, purkinje::JointCommand& cmd) noexcept override {
    cmd.mode = purkinje::CommandMode::kTorque;
    cmd.dof = in.state->dof;
    cmd.torque_nm.fill(++updates_ > kGoodUpdates ? std::numeric_limits<double>::quiet_NaN() : 0.0);
    return purkinje::Status::ok();
  }
  void deactivate() noexcept override {}
  void cleanup() override {}

 private:
  int updates_ = 0;
};

}  // namespace

PURKINJE_CONTROLLER_PLUGIN(NanTorque, "nan_torque")
