// A torque plugin that breaks the RT contract on purpose: every update allocates and touches
// 1 MiB (zero torque otherwise), up to 512 MiB, twice the memory watchdog's minimum bound, so
// the watchdog must trip before the leak ends. The memory is freed at cleanup.
#include <cstring>
#include <memory>
#include <vector>

#include "purkinje/plugin_api/controller_interface.hpp"

namespace {

constexpr std::size_t kBytesPerUpdate = 1u << 20;
constexpr std::size_t kMaxBlocks = 512;

class Leaky final : public purkinje::Controller {
 public:
  const char* name() const noexcept override { return "leaky"; }
  purkinje::CommandMode claimed_interface() const noexcept override { return purkinje::CommandMode::kTorque; }
  // leak_mib_per_update: 0 keeps the contract (a sweep's point that runs), 1 the leak.
  void configure(const purkinje::ControllerConfig& config) override {
    leaks_ = config.params.number("leak_mib_per_update", 1.0, 0.0, 1.0) > 0.0;
    blocks_.reserve(kMaxBlocks);
  }
  purkinje::Status activate(const purkinje::JointState&, const purkinje::JointCommand&) noexcept override {
    return purkinje::Status::ok();
  }
  purkinje::Status update(const purkinje::UpdateInput& in, purkinje::JointCommand& cmd) noexcept override {
    if (leaks_ && blocks_.size() < kMaxBlocks) {
      blocks_.push_back(std::unique_ptr<char[]>(new char[kBytesPerUpdate]));
      std::memset(blocks_.back().get(), 1, kBytesPerUpdate);  // resident, not only reserved
    }
    cmd.mode = purkinje::CommandMode::kTorque;
    cmd.dof = in.state->dof;
    cmd.torque_nm.fill(0.0);
    return purkinje::Status::ok();
  }
  void deactivate() noexcept override {}
  void cleanup() override { blocks_.clear(); }

 private:
  std::vector<std::unique_ptr<char[]>> blocks_;
  bool leaks_ = true;
};

}  // namespace

PURKINJE_CONTROLLER_PLUGIN(Leaky, "leaky")
