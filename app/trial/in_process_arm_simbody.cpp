#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/identified_chain.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"
#include "trial/forward_kinematics.hpp"
#include "trial/in_process_arm.hpp"

namespace purkinje::app {
namespace {

// M_jj(q): at rest, tau(q, 0, e_j) - tau(q, 0, 0) is M's column j (gravity and the assist spring cancel).
JointVector joint_inertia_kgm2(const sim::ArmModel& model, const JointVector& q) {
  JointVector zero{}, m{};
  const JointVector at_rest = model.inverse_dynamics_nm(q, zero, zero);
  for (std::size_t j = 0; j < model.dof(); ++j) {
    JointVector unit{};
    unit[j] = 1.0;
    m[j] = model.inverse_dynamics_nm(q, zero, unit)[j] - at_rest[j];
  }
  return m;
}

class SimbodyInProcessArm final : public InProcessArm {
 public:
  explicit SimbodyInProcessArm(const sim::ArmConfig& config) : arm_(config) {
    if (config.interaction_forces_csv.empty()) return;
    const std::filesystem::path parent = std::filesystem::path(config.interaction_forces_csv).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);  // fopen names the failure
    forces_csv_ = std::fopen(config.interaction_forces_csv.c_str(), "w");
    if (forces_csv_ == nullptr)
      throw ResourceError(config.interaction_forces_csv + ": cannot create: " + std::strerror(errno));
    std::fprintf(forces_csv_, "%s\n", kInteractionForcesCsvHeader);
    std::fflush(forces_csv_);
  }
  ~SimbodyInProcessArm() override {
    if (forces_csv_ == nullptr) return;
    if (trials_begun_ > 0) write_forces_row();
    std::fclose(forces_csv_);
  }
  SimbodyInProcessArm(const SimbodyInProcessArm&) = delete;
  SimbodyInProcessArm& operator=(const SimbodyInProcessArm&) = delete;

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
    arm_.set_guide(now.guide);
    if (forces_csv_ != nullptr && trials_begun_ > 0) write_forces_row();
    arm_.begin_trial();
    ++trials_begun_;
  }

 private:
  // Flushed at once, as trials.csv: a crash loses no finished trial.
  void write_forces_row() {
    const sim::InteractionForces& f = arm_.interaction_forces();
    const double period_s = arm_.config().control_period_s;
    std::fprintf(forces_csv_, "%llu", static_cast<unsigned long long>(trials_begun_ - 1));
    for (const sim::ForceStats* s : {&f.block, &f.push, &f.guide})
      std::fprintf(forces_csv_, ",%.6g,%.6g,%.6g", s->peak_n, s->mean_acting_n(),
                   static_cast<double>(s->acting_samples) * period_s);
    const sim::ContactStats& c = f.block_contact;
    std::fprintf(forces_csv_, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", c.onset_s, c.transient_peak_n, c.quasi_static_n,
                 c.quasi_static_peak_n, f.guide_work.person_j, f.guide_work.arm_j);
    std::fflush(forces_csv_);
  }

  sim::SimbodyArm arm_;
  std::FILE* forces_csv_ = nullptr;
  std::uint64_t trials_begun_ = 0;
};

class GravityHold final : public TorqueHold {
 public:
  GravityHold(const sim::ArmConfig& config, bool with_gravity)
      : model_(sim::load_arm_chain(config), config.s1_assist, sim::arm_friction(config)), with_gravity_(with_gravity) {
    JointVector q_ref{};
    for (std::size_t j = 0; j < config.initial_position_rad.size() && j < kMaxJoints; ++j)
      q_ref[j] = config.initial_position_rad[j];
    const JointVector inertia_kgm2 = joint_inertia_kgm2(model_, q_ref);
    for (std::size_t j = 0; j < model_.dof(); ++j) {
      limit_nm_[j] = model_.chain().joints[j].effort_nm;
      kd_nms_per_rad_[j] = 2.0 * kDampingRatio * std::sqrt(kKpNmPerRad * std::max(inertia_kgm2[j], 0.0));
    }
  }

  void hold_torque_nm(const JointVector& hold_rad, const JointState* state, JointVector& torque_nm) noexcept override {
    // ArmModel's holding torque is closed form and allocation-free (arm_model.hpp).
    torque_nm = JointVector{};
    if (with_gravity_) torque_nm = model_.holding_torque_nm(state != nullptr ? state->position_rad : hold_rad);
    if (state != nullptr) {
      for (std::size_t j = 0; j < model_.dof(); ++j)
        torque_nm[j] += kKpNmPerRad * (hold_rad[j] - state->position_rad[j]) -
                        kd_nms_per_rad_[j] * state->velocity_rad_s[j];
    }
    for (std::size_t j = 0; j < model_.dof(); ++j)
      if (limit_nm_[j] > 0.0) torque_nm[j] = std::clamp(torque_nm[j], -limit_nm_[j], limit_nm_[j]);
  }

 private:
  static constexpr double kKpNmPerRad = 30.0;  // the `hold` controller's
  // Each joint damped to this ratio on its own inertia at the arm's initial pose: the `hold`
  // controller's fixed 1.5 N m s/rad leaves S1 ringing (ratio about 0.1) after a fault in motion.
  static constexpr double kDampingRatio = 0.7;
  sim::ArmModel model_;
  bool with_gravity_;
  JointVector limit_nm_{};
  JointVector kd_nms_per_rad_{};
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

std::unique_ptr<TorqueHold> make_gravity_hold(const sim::ArmConfig& config, bool robot_compensates_gravity) {
  return std::make_unique<GravityHold>(config, !robot_compensates_gravity);
}

JointDynamics make_joint_dynamics(const sim::ArmConfig& config) {
  auto model = std::make_shared<const sim::ArmModel>(
      sim::load_urdf_chain(config.urdf_path, config.base_link, config.joints), config.s1_assist);
  JointDynamics d;
  for (std::size_t j = 0; j < model->dof(); ++j) d.damping_nms_per_rad[j] = model->chain().joints[j].damping_nms_per_rad;
  d.inertia_kgm2 = [model](const JointVector& q) { return joint_inertia_kgm2(*model, q); };
  return d;
}

}  // namespace purkinje::app
