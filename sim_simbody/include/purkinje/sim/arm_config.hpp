// Plain configuration of the simulated series-elastic arm (no Simbody types here, so
// the app can fill it from YAML without seeing Simbody).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "purkinje/joint_types.hpp"

namespace purkinje::sim {

// Series elastic actuator: rotor --(spring k, damper b)--> link.
struct SeaParams {
  double stiffness_nm_per_rad = 843.0;
  double rotor_inertia_kgm2 = 0.05;
  double damping_nms_per_rad = 5.0;
};

struct PidGains {
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
};

// Real Baxter S1 carries a gravity-assist spring the URDF lacks:
// tau_assist = -(offset + slope * q_s1), added to the link (see docs/ and validate-dynamics).
struct AssistSpring {
  bool enabled = true;
  double offset_nm = 37.3;
  double slope_nm_per_rad = 24.3;
};

struct ArmConfig {
  std::string urdf_path;
  std::string base_link = "left_arm_mount";
  std::vector<std::string> joints = {"left_s0", "left_s1", "left_e0", "left_e1",
                                     "left_w0", "left_w1", "left_w2"};
  std::vector<SeaParams> sea;                 // one per joint; empty = defaults by joint
  std::vector<PidGains> position_gains;       // POSITION mode PID; empty = defaults
  double position_loop_rate_hz = 1000.0;      // inner PID rate in POSITION mode
  bool gravity_compensation_in_torque_mode = false;  // as in the paper
  AssistSpring s1_assist;
  std::vector<double> initial_position_rad;   // empty = zero pose
  double control_period_s = 0.002;
  double integrator_accuracy = 1e-4;
};

// A perturbation a task schedules by trial number.
struct Payload {          // the paper's conical pendulum
  double mass_kg = 0.5;
  double rod_length_m = 0.3;
};
struct ElasticBand {      // spring from a fixed anchor to the end effector
  std::array<double, 3> anchor_m{0.0, 0.0, 0.0};  // in the arm's base frame
  double stiffness_n_per_m = 50.0;
  double rest_length_m = 0.1;
};
struct Push {             // force profile on the end effector
  std::array<double, 3> force_n{10.0, 0.0, 0.0};
  double start_s = 0.5;   // within the trial
  double duration_s = 0.2;
};
struct Block {            // stiff compliant wall the end effector meets
  std::array<double, 3> point_m{0.0, 0.0, 0.0};   // a point of the wall plane, base frame
  std::array<double, 3> normal{1.0, 0.0, 0.0};    // pointing to the free side
  double stiffness_n_per_m = 5000.0;
  double damping_ns_per_m = 50.0;
};

}  // namespace purkinje::sim
