// The forces SimbodyArm adds to the rigid arm, as one Simbody custom force: each series
// elastic actuator (spring + damper between rotor and link, motor torque on the rotor),
// URDF link damping, identified joint friction, the S1 assist spring, and the end-effector perturbations (the guide
// last). The rotors are this force's own state: Spong's reduced flexible-joint model, where
// a rotor turns on a ground-fixed axis and its spin is its only kinetic energy, so a rotor
// is J_r * rotor_accel = motor - sea: two auxiliary (z) states, not a Simbody body.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Simbody.h>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/types/joint_types.hpp"
#include "sea_w_matrix.hpp"

namespace purkinje::sim::detail {

// What the owner sets between steps; the force reads it on every evaluation.
struct ActuatorInputs {
  std::size_t dof = 0;
  JointVector motor_torque_nm{};       // held over a step, already saturated
  std::array<SeaParams, kMaxJoints> sea{};  // stiffness 0 = rigid joint
  JointVector link_damping_nms_per_rad{};
  std::array<JointFriction, kMaxJoints> friction{};  // identified; zero: none
  int assist_index = -1;
  AssistSpring assist;
  std::optional<ElasticBand> band;
  std::optional<Push> push;
  std::optional<Block> block;
  std::optional<Guide> guide;
  double trial_start_s = 0.0;

  bool has_rotor(std::size_t i) const { return sea[i].stiffness_nm_per_rad > 0.0; }
};

struct ArmBodies {
  std::vector<SimTK::MobilizedBody::Pin> links;
  SimTK::Vec3 tool_point;  // on links.back()
  // Each joint's q/u slot in the matter subsystem, read directly: getOneQ costs ~340 instructions a call.
  SimTK::SubsystemIndex matter_index;
  std::array<int, kMaxJoints> link_qu{};  // Pin: one q and one u, same index
  // Rotor j's angle is z[rotor_z[j]] and its rate z[rotor_z[j] + 1] of the force subsystem; -1: rigid.
  SimTK::SubsystemIndex force_index;
  std::array<int, kMaxJoints> rotor_z{};

  void index_coordinates(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s);
  double rotor_angle_rad(const SimTK::State& s, std::size_t j) const { return s.getZ(force_index)[rotor_z[j]]; }
  double rotor_rate_rad_s(const SimTK::State& s, std::size_t j) const { return s.getZ(force_index)[rotor_z[j] + 1]; }
  void set_rotor(SimTK::State& s, std::size_t j, double angle_rad, double rate_rad_s) const {
    SimTK::Vector& z = s.updZ(force_index);
    z[rotor_z[j]] = angle_rad;
    z[rotor_z[j] + 1] = rate_rad_s;
  }
};

// Spring (k only) torque a SEA's torque sensor reports, from a realized-Position state.
double spring_torque_nm(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s,
                        std::size_t joint);

// Whether the push acts at the state's time: inside its window of the trial.
bool push_acts(const ActuatorInputs& in, const SimTK::State& s);

// The push's force at the state's time: zero outside its window, its step or its sinusoid inside.
SimTK::Vec3 push_force_n(const ActuatorInputs& in, const SimTK::State& s);

// The block's force on the end effector (zero when clear of it); needs Stage::Velocity.
SimTK::Vec3 block_force_n(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s);

// The guiding hand's pull on the end effector, only inside its window; needs Stage::Velocity.
SimTK::Vec3 guide_pull_n(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s);

// The linear terms of SeaForce::calcForce that make the arm stiff (SEA spring and damper, link
// damping and the identified friction's slope at the present speed, the assist slope) at their indices in the system's y = (q, u, z), for the W matrix
// of the Rosenbrock-W step. Keep in step with calcForce.
std::array<StiffJoint, kMaxJoints> stiff_joints(const ActuatorInputs& in, const ArmBodies& bodies,
                                                const SimTK::State& s);

// The power of the guide's pull: the person's (pull . hand velocity) and what reaches the arm
// (pull . end-effector velocity); the grip's spring stores and its damper burns the difference.
struct GuidePower {
  double person_w = 0.0;
  double arm_w = 0.0;
};
GuidePower guide_power_w(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s);

// The identified friction and load on joint j's link (the joint supplies friction_torque_nm;
// the link feels its opposite). Its constant offset is a potential: joint_load_energy_j.
double joint_friction_on_link_nm(const ActuatorInputs& in, std::size_t joint, double qdot_rad_s);
double joint_load_energy_j(const ActuatorInputs& in, std::size_t joint, double q_rad);

// The rotors' kinetic energy, which Simbody's system energy does not hold (they are z states).
double rotor_kinetic_energy_j(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s);

class SeaForce final : public SimTK::Force::Custom::Implementation {
 public:
  // realizeTopology fills bodies->force_index and rotor_z: the layout of the z it allocates.
  SeaForce(const ActuatorInputs* inputs, ArmBodies* bodies, const SimTK::GeneralForceSubsystem* forces)
      : in_(inputs), bodies_(bodies), forces_(forces) {}

  void realizeTopology(SimTK::State& s) const override;
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

 private:
  const ActuatorInputs* in_;
  ArmBodies* bodies_;
  const SimTK::GeneralForceSubsystem* forces_;
};

}  // namespace purkinje::sim::detail
