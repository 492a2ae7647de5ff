# 6 joints of hexa6.urdf from 'base_link' to 'tool', written by `purkinje arm init`.
# Paths are relative to this file's folder.
urdf: hexa6.urdf
# The chain's root: its frame is the world, gravity along its -z.
base_link: base_link
# The moving joints between base_link and the tip, base first (the URDF's fixed joints welded in).
joints: [shoulder_pan, shoulder_lift, elbow, wrist_pitch, wrist_roll, wrist_flex]
# From the URDF's <limit>, for reference (the loader reads them there, not here):
#   lower_rad:      [-2.9, -2, -2.6, -2.6, -2.9, -2.6]
#   upper_rad:      [2.9, 2, 2.6, 2.6, 2.9, 2.6]
#   effort_nm:      [40, 40, 20, 8, 8, 8]
#   velocity_rad_s: [2, 2, 2.5, 3, 3, 3]

# One series elastic actuator per joint, in the order of `joints`.
# Stiffness: as given to `arm init` (0 = a rigid joint: no rotor, the motor torque acts on the link).
# Rotor inertia (reflected through the gearbox) and spring damping are estimates by Baxter's rule:
# the rotor-on-spring mode f = 21 Hz (25 Hz on the last three joints, a wrist), J_r = k / (2 pi f)^2,
# damping ratio zeta = 0.35, b = 2 zeta sqrt(k J_r); 3 significant figures.
sea:
  stiffness_nm_per_rad: [800, 800, 500, 250, 250, 250]
  rotor_inertia_kgm2: [0.046, 0.046, 0.0287, 0.0101, 0.0101, 0.0101]
  damping_nms_per_rad: [4.24, 4.24, 2.65, 1.11, 1.11, 1.11]

# POSITION mode: joint PID on the link angle at position_loop_rate_hz plus gravity compensation.
# By the rule of sim::default_position_gains (app/experiment/gain_rule.hpp): each joint linearised
# (rotor on its spring, the link's own inertia M_jj over 65 poses: the reference pose,
# the middle of each joint's limits, and every corner between each joint's quarter and three-quarter
# points). D puts the slowest pole furthest left with every pole damped zeta >= 0.3, I = 2 P; P is half
# the largest P that rule accepts (past a few hundred N m/rad the slowest pole hardly moves), at most
# effort / 0.01 rad and M_min (2 pi rate / 20)^2 (a rigid joint's bound). 3 significant figures.
#   reference_pose_rad: [0, 0, 0, 0, 0, 0]
#   M_jj_min_kgm2:      [0.007565, 0.649337, 0.196807, 0.0161258, 0.000459, 0.00021]
#   M_jj_max_kgm2:      [0.773344, 1.18152, 0.25565, 0.01735, 0.000511921, 0.00021]
position_gains:
  p: [341, 154, 116, 129, 45.3, 20.7]
  i: [682, 308, 232, 258, 90.6, 41.4]
  d: [13.2, 11.4, 4.65, 1.35, 1.39, 0.925]
# The inner PID's rate in POSITION mode (Hz).
position_loop_rate_hz: 1000

# As in the paper: in torque mode the controller learns all the torque, gravity included.
gravity_compensation_in_torque_mode: false

# Baxter's S1 carries a gravity-assist spring its URDF lacks (config/arm/baxter_left.yaml); this arm: none.
s1_assist_spring:
  enabled: false

# Integration (sim_simbody/README.md): ros2, a Rosenbrock-W step linearly implicit in the SEA springs
# and dampers, one step per hold of the command; the local error allowed per step; the step's cap (s).
integrator: ros2
integrator_accuracy: 3.0e-3
integrator_max_step_s: 2.0e-3
