// Plain configuration of the simulated series-elastic arm (no Simbody types here, so
// the app can fill it from YAML without seeing Simbody).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "purkinje/sim/joint_friction.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

// Series elastic actuator: rotor --(spring k, damper b)--> link. Figures are link-side
// (after the gearbox). k = 843 / 250 N m/rad (shoulder+elbow / wrist) are often quoted
// for Baxter but unconfirmed by its maker. J_r and b are our choice (default_sea_params):
// the rotor-on-spring mode sqrt(k/J_r) sits at 21 Hz (shoulder, elbow) / 25 Hz (wrist),
// above the few-Hz band of the control and below the 250 Hz Nyquist rate of a 2 ms loop;
// b damps that mode (zeta = b / 2 sqrt(k J_r) ~ 0.35) as a real spring's hysteresis does.
// stiffness 0 = a rigid joint: no rotor, the motor torque acts on the link itself.
struct SeaParams {
  double stiffness_nm_per_rad = 843.0;
  double rotor_inertia_kgm2 = 0.05;
  double damping_nms_per_rad = 5.0;
};

// Defaults by joint name: {843, 0.05, 5} for shoulder and elbow, {250, 0.01, 1} for the
// wrist (names ending w0, w1, w2).
SeaParams default_sea_params(const std::string& joint_name);

struct PidGains {
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
};

// Real Baxter S1 carries a gravity-assist spring the URDF lacks; it applies
// tau_assist = -(offset + slope * q_s1) to the link. Sign fixed on the recorded arm
// (the real Baxter recordings): with ArmModel's tau_ID (the torque the joint supplies),
// recorded S1 = tau_ID + (offset + slope q) leaves 1.3-4.5 N m RMS of 16 N m, the other
// sign 39-42 N m. It helps: S1 must hold ~ -50 N m at q_s1 = 0 and the spring gives -37.
struct AssistSpring {
  bool enabled = true;
  double offset_nm = 37.3;
  double slope_nm_per_rad = 24.3;
  std::string joint = "left_s1";
};

// The maker's Gazebo simulator gains for the joint (by its name's last two letters,
// s0 ... w2; {0, 0, 0} for an unknown joint). Tuned for a rigid arm: on the series
// springs E0, E1 and the wrist oscillate and grow (tests/sim position_control_test).
PidGains gazebo_position_gains(const std::string& joint_name);
// The gains POSITION mode uses by default: stable on the springs (settle < 1 s).
PidGains default_position_gains(const std::string& joint_name);

// The arm's dynamics identified from recordings (`purkinje identify-dynamics`), one entry per
// joint: the moving link's inertial values replace the URDF's (welded links lumped in, link
// frame), and the friction replaces the URDF's damping.
struct IdentifiedDynamics {
  std::string source;  // the parameter file, for messages
  std::vector<Inertial> links;
  std::vector<JointFriction> friction;
};

// Why `inertial` cannot be a rigid body, or empty if it can: the mass must be > 0 and the
// inertia about the COM positive definite with every principal moment below the sum of the
// other two (the triangle inequalities), i.e. 1/2 tr(I) 1 - I positive definite.
std::string inertial_inconsistency(const Inertial& inertial);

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
  std::optional<IdentifiedDynamics> dynamics;  // none: the URDF's inertia and damping
  std::vector<double> initial_position_rad;   // empty = zero pose
  double control_period_s = 0.002;
  // "ros2": a Rosenbrock-W step implicit in the SEA springs and dampers (sim_simbody/README.md),
  // one step of two evaluations per hold of the command. "rk_merson" (the scheme before, with
  // accuracy 1e-4 and steps capped at 1 ms: the stiff hand mode, about -2,900/s, sits at its
  // stability edge near 1.2 ms) and "semi_explicit_euler2" are Simbody's own.
  std::string integrator = "ros2";
  // Local error allowed per step (Simbody's norm: RMS over q, u and z, each relative to
  // max(1, |y|)); for ros2 that of its embedded first-order solution, a bound of its own.
  double integrator_accuracy = 3e-3;
  double integrator_max_step_s = 2e-3;
  // The app's in-process arm writes each trial's interaction forces here (empty: not written).
  std::string interaction_forces_csv;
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
  // 0: force_n held over the window (a step); > 0: force_n sin(2 pi f (t - start_s)), a
  // shaker's sinusoid, as dynamic stiffness is measured.
  double frequency_hz = 0.0;
};
// A person guiding the arm by hand: a spring-damper from the end effector to a hand point
// that moves along a straight path from `from_m` to `to_m` over the window (then rests there).
struct Guide {
  std::array<double, 3> from_m{0.0, 0.0, 0.0};  // base frame
  std::array<double, 3> to_m{0.0, 0.0, 0.0};
  double start_s = 0.5;   // within the trial
  double duration_s = 1.0;
  double stiffness_n_per_m = 200.0;  // a relaxed human grip (Tsuji et al. report 100-1000 N/m)
  double damping_ns_per_m = 10.0;
};
struct Block {            // stiff compliant wall the end effector meets
  std::array<double, 3> point_m{0.0, 0.0, 0.0};   // a point of the wall plane, base frame
  std::array<double, 3> normal{1.0, 0.0, 0.0};    // pointing to the free side
  double stiffness_n_per_m = 5000.0;
  double damping_ns_per_m = 50.0;
  double start_s = 0.0;  // within the trial: the wall is there from then on (an obstacle that appears)
};

}  // namespace purkinje::sim
