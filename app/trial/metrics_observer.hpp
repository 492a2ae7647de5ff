// Feeds each tick into the trial's metrics on the RT thread. The torque it scores is the
// commanded one in torque mode; in position mode the sim's applied motor torque (the
// backend closes the position loop itself, so the command carries no torque), or over DDS,
// where no motor torque travels, the measured joint effort. A tick held for stale state is
// not scored: its state is not the arm's.
#pragma once

#include "purkinje/loop/control_loop.hpp"
#include "trial/in_process_arm.hpp"
#include "trial/trial_metrics.hpp"

namespace purkinje::app {

class MetricsObserver final : public TickObserver {
 public:
  // `arm` null: the arm is not in this process.
  MetricsObserver(TrialMetrics& metrics, const InProcessArm* arm) : metrics_(metrics), arm_(arm) {}

  void on_tick(const TickRecord& r) noexcept override {
    if (r.state_stale) {
      metrics_.add_stale(r.reference.position_rad);
      return;
    }
    const JointVector torque = r.command.mode == CommandMode::kTorque ? r.command.torque_nm
                               : arm_ != nullptr                      ? arm_->motor_torque_nm()
                                                                      : r.state.effort_nm;
    metrics_.add(r.reference.position_rad, r.state.position_rad, torque, r.compute_us);
  }

 private:
  TrialMetrics& metrics_;
  const InProcessArm* arm_;
};

}  // namespace purkinje::app
