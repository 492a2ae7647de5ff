// Baxter's arm (any URDF revolute chain) with a series elastic actuator per joint, as a
// lockstep HAL backend: each write() holds the command for one control period and
// integrates exactly to the period's end.
//
//   rotor (J_r, driven by the motor torque) --spring k, damper b-- link (URDF body)
//
// read() reports link angle and velocity and effort = k (rotor - link), the spring torque
// a real SEA measures. TORQUE mode: the command acts on the rotor, saturated at the URDF
// effort limit. POSITION mode: Baxter-like factory control, a joint PID on the link angle
// at position_loop_rate_hz plus the model's holding torque, on the rotor, saturated.
// Perturbation setters, reset and begin_trial are off-RT (between trials).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "purkinje/hal_api/hardware_interface.hpp"
#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/arm_model.hpp"

namespace purkinje::sim {

// |F| of one interaction over a trial, sampled at each control period's end.
struct ForceStats {
  double peak_n = 0.0;
  double sum_n = 0.0;
  std::uint64_t acting_samples = 0;  // samples with |F| > 0
  double mean_acting_n() const noexcept { return acting_samples == 0 ? 0.0 : sum_n / static_cast<double>(acting_samples); }
  void add(double f_n) noexcept {
    if (f_n <= 0.0) return;
    peak_n = f_n > peak_n ? f_n : peak_n;
    sum_n += f_n;
    ++acting_samples;
  }
};

// ISO/TS 15066 counts a contact's first 0.5 s as transient (an impact the body may recoil
// from) and what it holds after as quasi-static (clamping), with limits half the transient ones.
inline constexpr double kTransientContactS = 0.5;

// One contact over a trial, split at kTransientContactS after its onset (the first sample in
// contact), sampled at each control period's end as ForceStats is.
struct ContactStats {
  double onset_s = -1.0;             // trial time of the first sample in contact; -1: none
  double transient_peak_n = 0.0;     // max |F| over [onset, onset + kTransientContactS)
  double quasi_static_n = 0.0;       // |F| at the first sample at or after onset + kTransientContactS
  double quasi_static_peak_n = 0.0;  // max |F| from then to the trial's end
  void add(double trial_time_s, double f_n) noexcept {
    if (onset_s < 0.0) {
      if (f_n <= 0.0) return;
      onset_s = trial_time_s;
    }
    if (trial_time_s < onset_s + kTransientContactS) {
      transient_peak_n = f_n > transient_peak_n ? f_n : transient_peak_n;
      return;
    }
    if (!quasi_static_started_) quasi_static_n = f_n;
    quasi_static_started_ = true;
    quasi_static_peak_n = f_n > quasi_static_peak_n ? f_n : quasi_static_peak_n;
  }

 private:
  bool quasi_static_started_ = false;
};

// The work of the guide's pull over a trial (J), by the rectangle rule at the control period:
// the person's (on the hand's path) and what reached the arm (on the end effector's).
struct GuideWork {
  double person_j = 0.0;
  double arm_j = 0.0;
};

// What the environment pushed on the end effector since begin_trial().
struct InteractionForces {
  ForceStats block, push, guide;
  ContactStats block_contact;
  GuideWork guide_work;
};

class SimbodyArm final : public HardwareInterface {
 public:
  // Throws UrdfError (the URDF) or SimulationError (the config) with the field named.
  explicit SimbodyArm(const ArmConfig& config);
  ~SimbodyArm() override;
  SimbodyArm(const SimbodyArm&) = delete;
  SimbodyArm& operator=(const SimbodyArm&) = delete;

  const char* name() const noexcept override { return "simbody"; }
  std::size_t dof() const noexcept override;
  std::vector<std::string> joint_names() const override;
  JointVector effort_limit_nm() const noexcept override;
  bool supports(CommandMode mode) const noexcept override;
  bool steps_time() const noexcept override { return true; }

  Status read(JointState& state) noexcept override;
  Status write(const JointCommand& command) noexcept override;

  // Off-RT. Links and rotors at q, at rest; each rotor ahead of its link by the static
  // deflection of the holding torque, so the arm stays put if the motors hold it.
  void reset(const JointVector& q_rad);
  void begin_trial();  // trial time (for Push) restarts at zero

  // Off-RT perturbations; std::nullopt removes one. A payload rebuilds the system
  // (it adds a body), keeping the arm's state; it starts hanging still.
  void set_payload(std::optional<Payload> payload);
  void set_elastic_band(std::optional<ElasticBand> band);
  void set_push(std::optional<Push> push);
  void set_block(std::optional<Block> block);
  void set_guide(std::optional<Guide> guide);

  double time_s() const noexcept;
  double trial_time_s() const noexcept;
  double contact_force_n() const noexcept;  // block force magnitude at the last step's end
  double guide_force_n() const noexcept;    // guide force magnitude at the last step's end
  const InteractionForces& interaction_forces() const noexcept;  // since begin_trial()
  std::array<double, 3> end_effector_position_m() const;
  JointVector rotor_position_rad() const noexcept;  // rigid joints report the link angle
  JointVector motor_torque_nm() const noexcept;      // last applied, after saturation
  // Kinetic + potential (gravity, springs) energy of everything simulated.
  double mechanical_energy_j() const;
  // Evaluations of the equations of motion since the last reset or rebuild: the arm's cost
  // in a unit that does not move with machine load.
  std::uint64_t realizations() const noexcept;
  const ArmModel& model() const noexcept;
  const ArmConfig& config() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace purkinje::sim
