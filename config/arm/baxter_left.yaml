# Baxter's left arm as the simulated series-elastic arm (sim::ArmConfig).
# Paths are relative to this file's folder.
urdf: ../baxter/baxter.urdf
base_link: left_arm_mount
joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]

# One series elastic actuator per joint, in the order of `joints`.
# 843 N m/rad (shoulder, elbow) and 250 N m/rad (wrist) are the spring stiffnesses often
# quoted for Baxter, but Rethink never confirmed them: treat them as plausible, not measured.
# Rotor inertia (reflected through the gearbox) and spring damping are our estimates: they put
# the rotor-on-spring mode at 21 Hz (shoulder, elbow) / 25 Hz (wrist), damping ratio ~0.35.
sea:
  stiffness_nm_per_rad: [843, 843, 843, 843, 250, 250, 250]
  rotor_inertia_kgm2: [0.05, 0.05, 0.05, 0.05, 0.01, 0.01, 0.01]
  damping_nms_per_rad: [5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0]

# POSITION mode (the factory baseline): joint PID on the link angle at 1 kHz plus gravity
# compensation. The maker's Gazebo gains (s0 700/0.01/25, s1 10000/100/100, e0 4500/35/1,
# e1 5500/60/2, w0 1000/30/0.01, w1 900/0.1/0.01, w2 1000/0.1/0.01) are unstable on E0..W2 once
# the joints have springs (Gazebo's joints are rigid): see sim_simbody/README.md and
# tests/sim/position_control_test.cpp. These are sim::default_position_gains(): per joint, the
# P, D pair that puts the slowest pole furthest left with every pole damped zeta >= 0.3, I = 2 P.
position_gains:
  p: [1700.0, 1200.0, 210.0, 860.0, 47.0, 59.0, 60.0]
  i: [3400.0, 2400.0, 420.0, 1720.0, 94.0, 118.0, 120.0]
  d: [50.0, 39.0, 8.0, 13.5, 0.86, 0.86, 0.86]
position_loop_rate_hz: 1000

# As in the paper: in torque mode the cerebellum learns all the torque, gravity included.
gravity_compensation_in_torque_mode: false

# The real S1 carries a gravity-assist spring the URDF lacks (see validate-dynamics).
s1_assist_spring:
  enabled: true
  offset_nm: 37.3
  slope_nm_per_rad: 24.3

# Integration (sim_simbody/README.md). ros2: a Rosenbrock-W step, linearly implicit in the SEA
# springs and dampers, so the stiff hand mode (the hand on its SEA damper, about -2,900/s) no
# longer caps the step: one step of two evaluations per hold of the command (2 ms; 1 ms in
# position mode, the PID's rate), split only when its error estimate exceeds the accuracy.
# Against a converged run, 2 s of `bench sim`'s motion: within 2e-5 rad (torque mode) and
# 4e-7 rad (position mode); RK-Merson capped at 1 ms (rk_merson, 1e-4, 1e-3) within 2e-8 and
# 3e-7 rad, at 10 evaluations a period against 2 and 4 (tests/sim/test_integration_accuracy.cpp).
integrator: ros2
integrator_accuracy: 3.0e-3
integrator_max_step_s: 2.0e-3
