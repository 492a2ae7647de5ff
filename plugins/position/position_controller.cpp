// `position`: hands the reference position to the backend's own position loop.
#include <string>

#include "purkinje/controller_interface.hpp"

namespace purkinje {
namespace {

class PositionController final : public Controller {
 public:
  const char* name() const noexcept override { return "position"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kPosition; }

  // No parameters: any key given is left untaken, so the app reports it as unknown.
  void configure(const ControllerConfig& config) override {
    if (config.dof == 0 || config.dof > kMaxJoints)
      throw ParameterError("position: dof: expected 1.." + std::to_string(kMaxJoints) + ", got " +
                           std::to_string(config.dof));
    dof_ = config.dof;
  }

  Status activate(const JointState& state, const JointCommand& /*last_command*/) noexcept override {
    if (state.dof != dof_) return Status::error("position: state dof differs from the configured dof");
    return Status::ok();
  }

  Status update(const UpdateInput& input, JointCommand& command) noexcept override {
    if (input.reference == nullptr) return Status::error("position: no reference");
    if (input.reference->dof != dof_) return Status::error("position: reference dof differs from the configured dof");
    command.mode = CommandMode::kPosition;
    command.dof = dof_;
    command.position_rad = input.reference->position_rad;
    return Status::ok();
  }

  void deactivate() noexcept override {}
  void cleanup() override {}

 private:
  std::size_t dof_ = 0;
};

}  // namespace
}  // namespace purkinje

PURKINJE_CONTROLLER_PLUGIN(purkinje::PositionController, "position")
