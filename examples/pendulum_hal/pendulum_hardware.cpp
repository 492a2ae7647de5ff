#include "pendulum_hardware.hpp"

#include <cmath>
#include <string>

#include "purkinje/types/error.hpp"

namespace pendulum_hal {

namespace {

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok)
    throw purkinje::ConfigError("pendulum: " + field + ": expected " + expected + ", got " + std::to_string(got));
}

}  // namespace

PendulumHardware::PendulumHardware(const PendulumParams& params) : p_(params), theta_rad_(params.start_rad) {
  require(p_.mass_kg > 0.0, "mass_kg", "a positive mass", p_.mass_kg);
  require(p_.length_m > 0.0, "length_m", "a positive length", p_.length_m);
  require(p_.period_s > 0.0, "period_s", "a positive period", p_.period_s);
  require(p_.substeps > 0, "substeps", "at least 1", static_cast<double>(p_.substeps));
  require(p_.damping_nms_per_rad >= 0.0, "damping_nms_per_rad", "a number >= 0", p_.damping_nms_per_rad);
  require(p_.effort_limit_nm >= 0.0, "effort_limit_nm", "a number >= 0", p_.effort_limit_nm);
}

purkinje::JointVector PendulumHardware::effort_limit_nm() const noexcept {
  purkinje::JointVector limit{};
  limit[0] = p_.effort_limit_nm;
  return limit;
}

bool PendulumHardware::supports(purkinje::CommandMode mode) const noexcept {
  return mode == purkinje::CommandMode::kTorque;
}

purkinje::Status PendulumHardware::read(purkinje::JointState& state) noexcept {
  state = purkinje::JointState{};
  state.dof = 1;
  state.stamp_s = time_s_;
  state.position_rad[0] = theta_rad_;
  state.velocity_rad_s[0] = omega_rad_s_;
  state.effort_nm[0] = torque_nm_;
  return purkinje::Status::ok();
}

purkinje::Status PendulumHardware::write(const purkinje::JointCommand& command) noexcept {
  if (command.mode == purkinje::CommandMode::kNone) return purkinje::Status::ok();
  if (command.mode != purkinje::CommandMode::kTorque) return purkinje::Status::error("pendulum: torque mode only");
  if (command.dof != 1) return purkinje::Status::error("pendulum: expected a command for 1 joint");
  const double tau = command.torque_nm[0];
  if (!std::isfinite(tau)) return purkinje::Status::error("pendulum: a non-finite torque");
  torque_nm_ = tau;
  const double inertia = p_.mass_kg * p_.length_m * p_.length_m;
  const double h = p_.period_s / static_cast<double>(p_.substeps);
  for (std::size_t k = 0; k < p_.substeps; ++k) {
    const double alpha = (tau - p_.mass_kg * p_.gravity_m_s2 * p_.length_m * std::sin(theta_rad_) -
                          p_.damping_nms_per_rad * omega_rad_s_) / inertia;
    omega_rad_s_ += h * alpha;  // semi-implicit: the new velocity moves the angle
    theta_rad_ += h * omega_rad_s_;
  }
  time_s_ += p_.period_s;
  return purkinje::Status::ok();
}

}  // namespace pendulum_hal

extern "C" {
__attribute__((visibility("default"))) purkinje::HardwareInterface* pendulum_hal_create(
    const pendulum_hal::PendulumParams* params) {
  try {
    return new pendulum_hal::PendulumHardware(params != nullptr ? *params : pendulum_hal::PendulumParams{});
  } catch (...) {
    return nullptr;  // no exception crosses a C entry point
  }
}
__attribute__((visibility("default"))) void pendulum_hal_destroy(purkinje::HardwareInterface* hardware) {
  delete hardware;
}
}
