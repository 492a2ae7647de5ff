// A ControllerConfig for a 7-joint arm (Baxter's left arm), the circle task's ranges.
#pragma once

#include <cmath>
#include <string>

#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje::cerebellar::test {

// The paper's six learned joints (w2 held) and its scales (Sec. II, eqs. 5-7), as Baxter's tasks state them.
inline ParameterSet paper_params(const std::string& context = {}) {
  ParameterSet p(context);
  p.set_text("learned_joints", "s0 s1 e0 e1 w0 w1");
  p.set_numbers("dcn_torque_nm_per_spike", {0.75, 1.0, 0.375, 0.5, 0.05, 0.05});
  p.set_numbers("error_kp", {1.5, 2.0, 3.0, 2.0, 3.0, 3.0});
  p.set_numbers("error_kv", {1.5, 1.0, 3.0, 1.0, 3.0, 0.5});
  p.set_numbers("brake_kp", {20, 20, 20, 20, 3, 3});
  p.set_numbers("brake_kd", {5, 5, 5, 5, 1, 1});
  return p;
}

inline ControllerConfig baxter_config() {
  ControllerConfig c;
  c.dof = 7;
  c.period_s = 0.002;
  c.seed = 1234;
  c.joint_names = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  // Sheet: q and desired qdot ranges of the circle task; w2 is held.
  const double q_min[] = {-0.97, -0.48, -0.005, 0.58, -0.066, 0.24, -0.1};
  const double q_max[] = {-0.55, -0.03, 0.04, 1.80, 0.02, 1.02, 0.1};
  const double v_min[] = {-0.79, -0.75, -0.055, -1.8, -0.225, -1.1, -0.1};
  const double v_max[] = {0.53, 0.75, 0.08, 1.81, 0.097, 1.1, 0.1};
  const double limit[] = {50, 50, 50, 50, 15, 15, 15};  // Baxter's joint torque limits, N m
  for (std::size_t j = 0; j < 7; ++j) {
    c.envelope.position_min_rad[j] = q_min[j];
    c.envelope.position_max_rad[j] = q_max[j];
    c.envelope.velocity_min_rad_s[j] = v_min[j];
    c.envelope.velocity_max_rad_s[j] = v_max[j];
    c.effort_limit_nm[j] = limit[j];
  }
  c.params = paper_params();
  return c;
}

// A small network for fast closed-loop checks.
inline ControllerConfig small_config() {
  ControllerConfig c = baxter_config();
  c.params.set_numbers("mf_per_variable", {3});
  c.params.set_numbers("cells_per_side", {5});
  return c;
}

// Step n of a closed-loop stand-in: the desired state sweeps each joint's envelope at 0.5 Hz
// and the arm follows 70 ms behind, slightly short of it (so there is error to learn from).
inline void sweep_envelope(const ControllerConfig& c, int n, JointReference& desired, JointState& state) {
  constexpr double kPi = 3.14159265358979323846;
  const double t = 0.002 * n;
  for (std::size_t j = 0; j < 7; ++j) {
    const double lo = c.envelope.position_min_rad[j], hi = c.envelope.position_max_rad[j];
    desired.position_rad[j] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * std::sin(kPi * t + j);
    desired.velocity_rad_s[j] = 0.5 * (hi - lo) * kPi * std::cos(kPi * t + j);
    state.position_rad[j] = 0.5 * (lo + hi) + 0.45 * (hi - lo) * std::sin(kPi * (t - 0.07) + j);
  }
}

}  // namespace purkinje::cerebellar::test
