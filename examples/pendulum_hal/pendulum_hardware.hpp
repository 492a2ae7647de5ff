// A HAL backend built out of tree against the installed purkinje SDK alone
// (`purkinje/hal_api/hardware_interface.hpp`): one rigid pendulum, torque in, state out, in
// lockstep (each write() advances the pendulum one control period). To copy when writing a
// backend for your own arm.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/hal_api/hardware_interface.hpp"

namespace pendulum_hal {

// A point mass on a massless rod: I = m l^2, angle from the downward vertical,
// I theta'' = tau - m g l sin(theta) - b theta'.
struct PendulumParams {
  double mass_kg = 1.0;
  double length_m = 0.5;
  double damping_nms_per_rad = 0.5;
  double gravity_m_s2 = 9.81;
  double effort_limit_nm = 10.0;
  double period_s = 0.002;       // one write()
  std::size_t substeps = 20;     // semi-implicit Euler steps per period
  double start_rad = 0.0;
};

class PendulumHardware final : public purkinje::HardwareInterface {
 public:
  // Off-RT. Throws purkinje::ConfigError naming the field on a non-positive mass, length,
  // period or substep count, or a negative damping or effort limit.
  explicit PendulumHardware(const PendulumParams& params);

  const char* name() const noexcept override { return "pendulum"; }
  std::size_t dof() const noexcept override { return 1; }
  std::vector<std::string> joint_names() const override { return {"pendulum"}; }
  purkinje::JointVector effort_limit_nm() const noexcept override;
  bool supports(purkinje::CommandMode mode) const noexcept override;
  bool steps_time() const noexcept override { return true; }

  // RT: no allocation, lock, log, throw or system call.
  purkinje::Status read(purkinje::JointState& state) noexcept override;
  purkinje::Status write(const purkinje::JointCommand& command) noexcept override;

 private:
  PendulumParams p_;
  double theta_rad_;
  double omega_rad_s_ = 0.0;
  double torque_nm_ = 0.0;
  double time_s_ = 0.0;
};

}  // namespace pendulum_hal

// The module's entry points, so a program (or a test) that does not link the backend can
// dlopen it: one pendulum per call, destroyed by the module that made it.
extern "C" {
purkinje::HardwareInterface* pendulum_hal_create(const pendulum_hal::PendulumParams* params);
void pendulum_hal_destroy(purkinje::HardwareInterface* hardware);
}
