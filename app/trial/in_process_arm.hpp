// The simulated arm in this process (`run --hal sim`), as the run sees it. A build without
// the simulator (PURKINJE_BUILD_SIM=OFF) links in_process_arm_none.cpp instead of the Simbody one.
#pragma once

#include <array>
#include <memory>

#include "config/task_config.hpp"
#include "purkinje/hal_api/hardware_interface.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::app {

class InProcessArm {
 public:
  virtual ~InProcessArm() = default;
  virtual HardwareInterface& hardware() noexcept = 0;
  virtual void reset(const JointVector& q_rad) = 0;
  // Off-RT, between trials: the trial's perturbations (`before` null on the first) and its clock.
  // With config.interaction_forces_csv set, it also writes the previous trial's forces row
  // (the last trial's when the arm is destroyed).
  virtual void begin_trial(const TrialPerturbations& now, const TrialPerturbations* before) = 0;
  virtual JointVector motor_torque_nm() const noexcept = 0;  // last applied, after saturation
  virtual std::array<double, 3> end_effector_position_m(const JointVector& q_rad) const = 0;
};

// The columns of the per-trial interaction forces (N; the mean and the time, s, over the
// samples where the force acts); the block's contact split at its onset + 0.5 s
// (sim::ContactStats: onset -1 when none) and the guide's work (J, sim::GuideWork).
inline constexpr const char* kInteractionForcesCsvHeader =
    "trial,block_peak_n,block_mean_n,block_s,push_peak_n,push_mean_n,push_s,guide_peak_n,guide_mean_n,guide_s,"
    "block_onset_s,block_transient_peak_n,block_quasi_static_n,block_quasi_static_peak_n,"
    "guide_person_work_j,guide_arm_work_j";

bool have_simulator() noexcept;

// Throws NoSimulatorError without the simulator; UrdfError, SimulationError or ResourceError (the
// interaction forces file) on a bad arm.
std::unique_ptr<InProcessArm> make_in_process_arm(const sim::ArmConfig& config);

}  // namespace purkinje::app
