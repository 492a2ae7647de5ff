// Joint friction and load a URDF leaves out, as identified from a real arm's recordings
// (`purkinje identify-dynamics`): the torque the joint supplies beyond the rigid bodies'.
#pragma once

#include <cmath>

namespace purkinje::sim {

struct JointFriction {
  double viscous_nms_per_rad = 0.0;      // >= 0
  double coulomb_nm = 0.0;               // >= 0
  double coulomb_velocity_rad_s = 0.05;  // > 0: the width of the smooth sign
  double offset_nm = 0.0;                // a constant load (torque sensor zero, cables)
};

// viscous qdot + coulomb tanh(qdot / coulomb_velocity) + offset. The sign is smooth so the
// equations of motion stay Lipschitz: a hard sign chatters an integrator at every reversal.
inline double friction_torque_nm(const JointFriction& f, double qdot_rad_s) {
  double tau_nm = f.viscous_nms_per_rad * qdot_rad_s + f.offset_nm;
  if (f.coulomb_nm != 0.0) tau_nm += f.coulomb_nm * std::tanh(qdot_rad_s / f.coulomb_velocity_rad_s);
  return tau_nm;
}

// d friction_torque_nm / d qdot: the damping the friction adds at this speed (the smooth
// sign's slope, coulomb / width at rest, makes it stiff for an integrator near zero speed).
inline double friction_slope_nms_per_rad(const JointFriction& f, double qdot_rad_s) {
  double slope = f.viscous_nms_per_rad;
  if (f.coulomb_nm != 0.0) {
    const double t = std::tanh(qdot_rad_s / f.coulomb_velocity_rad_s);
    slope += f.coulomb_nm / f.coulomb_velocity_rad_s * (1.0 - t * t);
  }
  return slope;
}

}  // namespace purkinje::sim
