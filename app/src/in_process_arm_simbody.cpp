#include <memory>

#include "in_process_arm.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::app {
namespace {

class SimbodyInProcessArm final : public InProcessArm {
 public:
  explicit SimbodyInProcessArm(const sim::ArmConfig& config) : arm_(config) {}

  HardwareInterface& hardware() noexcept override { return arm_; }
  void reset(const JointVector& q_rad) override { arm_.reset(q_rad); }
  JointVector motor_torque_nm() const noexcept override { return arm_.motor_torque_nm(); }
  std::array<double, 3> end_effector_position_m(const JointVector& q_rad) const override {
    return arm_.model().end_effector_position_m(q_rad);
  }

  void begin_trial(const TrialPerturbations& now, const TrialPerturbations* before) override {
    // A payload rebuilds the Simbody system: only touch it when the schedule changes it.
    const auto same_payload = [&] {
      if (before == nullptr) return !now.payload;
      if (before->payload.has_value() != now.payload.has_value()) return false;
      return !now.payload || (before->payload->mass_kg == now.payload->mass_kg &&
                              before->payload->rod_length_m == now.payload->rod_length_m);
    };
    if (!same_payload()) arm_.set_payload(now.payload);
    arm_.set_elastic_band(now.elastic_band);
    arm_.set_push(now.push);
    arm_.set_block(now.block);
    arm_.begin_trial();
  }

 private:
  sim::SimbodyArm arm_;
};

}  // namespace

bool have_simulator() noexcept { return true; }

std::unique_ptr<InProcessArm> make_in_process_arm(const sim::ArmConfig& config) {
  return std::make_unique<SimbodyInProcessArm>(config);
}

ForwardKinematics make_forward_kinematics(const sim::ArmConfig& config) {
  auto model = std::make_shared<const sim::ArmModel>(
      sim::load_urdf_chain(config.urdf_path, config.base_link, config.joints), config.s1_assist);
  return [model](const JointVector& q) { return model->end_effector_position_m(q); };
}

}  // namespace purkinje::app
