#include "purkinje/sim/simbody_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Simbody.h>

#include "arm_integrator.hpp"
#include "purkinje/sim/identified_chain.hpp"
#include "purkinje/types/error.hpp"
#include "sea_force.hpp"
#include "simbody_chain.hpp"

namespace purkinje::sim {

using SimTK::Vec3;

namespace {

// The rod is "massless-ish": the point mass sits at its end; the tiny inertia only keeps
// Simbody's ball joint well posed.
SimTK::MassProperties payload_mass_properties(const Payload& p) {
  const Vec3 bob(0.0, 0.0, -p.rod_length_m);
  const SimTK::Inertia tiny(1e-6 * p.mass_kg * p.rod_length_m * p.rod_length_m);
  return SimTK::MassProperties(p.mass_kg, bob, tiny.shiftFromMassCenter(-bob, p.mass_kg));
}

std::string field(const std::string& name, std::size_t i) { return name + "[" + std::to_string(i) + "]"; }

}  // namespace

// The Simbody system; rebuilt whole when a payload comes or goes (it adds a body).
struct Plant {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  detail::ArmBodies bodies;
  std::optional<SimTK::MobilizedBody::Ball> payload;
  std::unique_ptr<detail::ArmIntegrator> integrator;

  Plant(const Chain& chain, const detail::ActuatorInputs& inputs, const std::optional<Payload>& pay,
        const ArmConfig& config) {
    SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, kGravity_m_s2);
    bodies.links = detail::add_chain(matter, chain);
    bodies.tool_point = detail::to_vec3(chain.tool_offset_m);
    if (pay) {
      payload = SimTK::MobilizedBody::Ball(bodies.links.back(), SimTK::Transform(bodies.tool_point),
                                           SimTK::Body::Rigid(payload_mass_properties(*pay)),
                                           SimTK::Transform());
    }
    SimTK::Force::Custom(forces, new detail::SeaForce(&inputs, &bodies, &forces));
    system.realizeTopology();
    bodies.index_coordinates(matter, system.getDefaultState());
    integrator = detail::make_arm_integrator(system, config, stiff_layout(inputs));
  }

  // What the Rosenbrock-W step holds implicitly: SeaForce's linear terms, and a payload's quaternion.
  detail::StiffLayout stiff_layout(const detail::ActuatorInputs& inputs) const {
    const SimTK::State& s = system.getDefaultState();
    detail::StiffLayout layout;
    layout.n_joints = inputs.dof;
    layout.joints = detail::stiff_joints(inputs, bodies, s);
    if (payload && payload->getNumQ(s) == 4) {
      layout.quaternion_q = s.getQStart(bodies.matter_index) + payload->getFirstQIndex(s);
    }
    return layout;
  }

  const SimTK::State& state() const { return integrator->state(); }
};

struct SimbodyArm::Impl {
  ArmConfig config;
  Chain chain;
  ArmModel model;
  std::size_t dof = 0;
  JointVector effort_limit_nm{};
  std::array<PidGains, kMaxJoints> gains{};
  int pid_substeps = 1;
  detail::ActuatorInputs inputs;
  std::optional<Payload> payload;
  std::unique_ptr<Plant> plant;

  // Lockstep bookkeeping: boundaries are start + n * dt, so time never drifts.
  double interval_start_s = 0.0;
  std::uint64_t substeps_done = 0;
  CommandMode last_mode = CommandMode::kNone;
  JointVector pid_integral{};
  double contact_force_n = 0.0;
  double guide_force_n = 0.0;
  InteractionForces forces;
  bool started = false;

  explicit Impl(const ArmConfig& c)
      : config(c),
        chain(load_arm_chain(c)),
        model(chain, c.s1_assist, arm_friction(c)),
        dof(chain.joints.size()) {
    validate_and_fill();
    plant = std::make_unique<Plant>(chain, inputs, payload, config);
    JointVector q0{};
    for (std::size_t j = 0; j < config.initial_position_rad.size(); ++j) q0[j] = config.initial_position_rad[j];
    reset(q0);
  }

  void validate_and_fill() {
    if (!(config.control_period_s > 0.0)) {
      throw SimulationError("ArmConfig.control_period_s must be > 0 s");
    }
    if (!(config.integrator_accuracy > 0.0 && config.integrator_accuracy < 1.0)) {
      throw SimulationError("ArmConfig.integrator_accuracy must be in (0, 1)");
    }
    if (!(config.integrator_max_step_s > 0.0)) {
      throw SimulationError("ArmConfig.integrator_max_step_s must be > 0 s");
    }
    if (config.integrator != "ros2" && config.integrator != "rk_merson" && config.integrator != "semi_explicit_euler2") {
      throw SimulationError("ArmConfig.integrator must be \"ros2\", \"rk_merson\" or \"semi_explicit_euler2\", got \"" +
                                  config.integrator + "\"");
    }
    const double substeps = config.control_period_s * config.position_loop_rate_hz;
    pid_substeps = static_cast<int>(std::lround(substeps));
    if (pid_substeps < 1 || std::abs(substeps - pid_substeps) > 1e-9) {
      throw SimulationError(
          "ArmConfig.position_loop_rate_hz must be a whole multiple of the control rate (got " +
          std::to_string(config.position_loop_rate_hz) + " Hz at a " +
          std::to_string(config.control_period_s) + " s period)");
    }
    if (!config.sea.empty() && config.sea.size() != dof) {
      throw SimulationError("ArmConfig.sea must be empty or have one entry per joint (" +
                                  std::to_string(dof) + ")");
    }
    if (!config.position_gains.empty() && config.position_gains.size() != dof) {
      throw SimulationError("ArmConfig.position_gains must be empty or have one entry per joint (" +
                                  std::to_string(dof) + ")");
    }
    if (!config.initial_position_rad.empty() && config.initial_position_rad.size() != dof) {
      throw SimulationError("ArmConfig.initial_position_rad must be empty or have one entry per joint (" +
                                  std::to_string(dof) + ")");
    }
    inputs.dof = dof;
    for (std::size_t j = 0; j < dof; ++j) {
      const ChainJoint& joint = chain.joints[j];
      const SeaParams sea = config.sea.empty() ? default_sea_params(joint.name) : config.sea[j];
      if (sea.stiffness_nm_per_rad < 0.0 ||
          (sea.stiffness_nm_per_rad > 0.0 && !(sea.rotor_inertia_kgm2 > 0.0)) ||
          sea.damping_nms_per_rad < 0.0) {
        throw SimulationError("ArmConfig." + field("sea", j) +
                                    ": stiffness >= 0 (0 = rigid), rotor_inertia > 0, damping >= 0");
      }
      inputs.sea[j] = sea;
      inputs.link_damping_nms_per_rad[j] = joint.damping_nms_per_rad;
      inputs.friction[j] = model.joint_friction(j);
      gains[j] = config.position_gains.empty() ? default_position_gains(joint.name) : config.position_gains[j];
      effort_limit_nm[j] = joint.effort_nm;
      if (joint.name == config.s1_assist.joint && config.s1_assist.enabled) {
        inputs.assist_index = static_cast<int>(j);
      }
    }
    inputs.assist = config.s1_assist;
  }

  const SimTK::State& state() const { return plant->state(); }
  double time() const { return state().getTime(); }

  JointVector link_q(const SimTK::State& s) const {
    JointVector q{};
    for (std::size_t j = 0; j < dof; ++j) q[j] = plant->bodies.links[j].getOneQ(s, 0);
    return q;
  }

  void hang_payload(SimTK::State& s) const {
    if (!plant->payload) return;
    plant->system.realize(s, SimTK::Stage::Position);
    const SimTK::Rotation& R_GE = plant->bodies.links.back().getBodyRotation(s);
    plant->payload->setQToFitRotation(s, ~R_GE);  // rod along gravity
    plant->payload->setU(s, Vec3(0.0));
  }

  void restart(SimTK::State& s) {
    plant->system.realize(s, SimTK::Stage::Velocity);
    plant->integrator->initialize(s);
    started = true;
    interval_start_s = time();
    substeps_done = 0;
    contact_force_n = detail::block_force_n(inputs, plant->bodies, state()).norm();
  }

  void reset(const JointVector& q) {
    for (std::size_t j = 0; j < dof; ++j) {
      const ChainJoint& joint = chain.joints[j];
      if (!(q[j] >= joint.lower_rad && q[j] <= joint.upper_rad)) {
        throw SimulationError("SimbodyArm::reset: q[" + std::to_string(j) + "] (" + joint.name +
                                    ") = " + std::to_string(q[j]) + " rad is outside the URDF <limit> [" +
                                    std::to_string(joint.lower_rad) + ", " + std::to_string(joint.upper_rad) + "]");
      }
    }
    const JointVector hold = model.holding_torque_nm(q);
    SimTK::State s = plant->system.getDefaultState();
    s.setTime(started ? time() : 0.0);  // the lockstep clock only moves forward
    for (std::size_t j = 0; j < dof; ++j) {
      plant->bodies.links[j].setOneQ(s, 0, q[j]);
      plant->bodies.links[j].setOneU(s, 0, 0.0);
      inputs.motor_torque_nm[j] = std::clamp(hold[j], -effort_limit_nm[j], effort_limit_nm[j]);
      if (inputs.has_rotor(j)) plant->bodies.set_rotor(s, j, q[j] + hold[j] / inputs.sea[j].stiffness_nm_per_rad, 0.0);
    }
    hang_payload(s);
    pid_integral.fill(0.0);
    restart(s);
  }

  void rebuild() {
    const SimTK::State old = state();
    const auto old_plant = std::move(plant);
    plant = std::make_unique<Plant>(chain, inputs, payload, config);
    SimTK::State s = plant->system.getDefaultState();
    s.setTime(old.getTime());
    for (std::size_t j = 0; j < dof; ++j) {
      plant->bodies.links[j].setOneQ(s, 0, old_plant->bodies.links[j].getOneQ(old, 0));
      plant->bodies.links[j].setOneU(s, 0, old_plant->bodies.links[j].getOneU(old, 0));
      if (inputs.has_rotor(j)) {
        plant->bodies.set_rotor(s, j, old_plant->bodies.rotor_angle_rad(old, j), old_plant->bodies.rotor_rate_rad_s(old, j));
      }
    }
    hang_payload(s);
    restart(s);
  }

  // Holds the motor torques over one sub-period and integrates exactly to its end.
  void step(double boundary_s) { plant->integrator->step_to(boundary_s); }

  double saturate(std::size_t j, double torque_nm) const {
    return std::clamp(torque_nm, -effort_limit_nm[j], effort_limit_nm[j]);
  }

  Status write(const JointCommand& cmd) noexcept {
    if (cmd.mode != CommandMode::kTorque && cmd.mode != CommandMode::kPosition) {
      return Status::error("simbody: command mode must be torque or position");
    }
    if (cmd.dof != dof) return Status::error("simbody: command dof differs from the arm's");
    const JointVector& values = cmd.mode == CommandMode::kTorque ? cmd.torque_nm : cmd.position_rad;
    for (std::size_t j = 0; j < dof; ++j) {
      if (!std::isfinite(values[j])) return Status::error("simbody: command holds a non-finite value");
    }
    if (cmd.mode != last_mode) pid_integral.fill(0.0);
    last_mode = cmd.mode;

    const int substeps = cmd.mode == CommandMode::kPosition ? pid_substeps : 1;
    const double dt_s = config.control_period_s / pid_substeps;
    for (int k = 0; k < substeps; ++k) {
      const SimTK::State& s = state();
      if (cmd.mode == CommandMode::kTorque) {
        JointVector hold{};
        if (config.gravity_compensation_in_torque_mode) hold = model.holding_torque_nm(link_q(s));
        for (std::size_t j = 0; j < dof; ++j) inputs.motor_torque_nm[j] = saturate(j, cmd.torque_nm[j] + hold[j]);
        substeps_done += static_cast<std::uint64_t>(pid_substeps);
      } else {
        const JointVector q = link_q(s);
        const JointVector hold = model.holding_torque_nm(q);
        for (std::size_t j = 0; j < dof; ++j) {
          const PidGains& g = gains[j];
          const double error = cmd.position_rad[j] - q[j];
          pid_integral[j] += error * dt_s;
          // Anti-windup: the integral alone may not ask for more than the motor has.
          if (g.i > 0.0) {
            const double cap = effort_limit_nm[j] / g.i;
            pid_integral[j] = std::clamp(pid_integral[j], -cap, cap);
          }
          // D on the measured velocity, not the error: a step command gives no kick.
          const double pid = g.p * error + g.i * pid_integral[j] - g.d * plant->bodies.links[j].getOneU(s, 0);
          inputs.motor_torque_nm[j] = saturate(j, pid + hold[j]);
        }
        ++substeps_done;
      }
      step(interval_start_s + static_cast<double>(substeps_done) * dt_s);
    }
    record_forces();
    return Status::ok();
  }

  // RT: |F| of each interaction at the period's end, into the trial's statistics.
  void record_forces() noexcept {
    const SimTK::State& s = state();
    contact_force_n = detail::block_force_n(inputs, plant->bodies, s).norm();
    guide_force_n = detail::guide_pull_n(inputs, plant->bodies, s).norm();
    forces.block.add(contact_force_n);
    forces.guide.add(guide_force_n);
    if (detail::push_acts(inputs, s)) forces.push.add(detail::push_force_n(inputs, s).norm());
    if (inputs.block) forces.block_contact.add(s.getTime() - inputs.trial_start_s, contact_force_n);
    if (inputs.guide) add_guide_work(s);
  }

  void add_guide_work(const SimTK::State& s) noexcept {
    const detail::GuidePower p = detail::guide_power_w(inputs, plant->bodies, s);
    forces.guide_work.person_j += p.person_w * config.control_period_s;
    forces.guide_work.arm_j += p.arm_w * config.control_period_s;
  }

  Status read(JointState& out) const noexcept {
    const SimTK::State& s = state();
    const detail::ArmBodies& b = plant->bodies;
    const SimTK::Vector& q = s.getQ(b.matter_index);
    const SimTK::Vector& u = s.getU(b.matter_index);
    out.dof = dof;
    out.stamp_s = s.getTime();
    for (std::size_t j = 0; j < dof; ++j) {
      out.position_rad[j] = q[b.link_qu[j]];
      out.velocity_rad_s[j] = u[b.link_qu[j]];
      out.effort_nm[j] = detail::spring_torque_nm(inputs, plant->bodies, s, j);
    }
    return Status::ok();
  }
};

SimbodyArm::SimbodyArm(const ArmConfig& config) : impl_(std::make_unique<Impl>(config)) {}
SimbodyArm::~SimbodyArm() = default;

std::size_t SimbodyArm::dof() const noexcept { return impl_->dof; }

std::vector<std::string> SimbodyArm::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : impl_->chain.joints) names.push_back(j.name);
  return names;
}

JointVector SimbodyArm::effort_limit_nm() const noexcept { return impl_->effort_limit_nm; }

bool SimbodyArm::supports(CommandMode mode) const noexcept {
  return mode == CommandMode::kTorque || mode == CommandMode::kPosition;
}

Status SimbodyArm::read(JointState& state) noexcept { return impl_->read(state); }
Status SimbodyArm::write(const JointCommand& command) noexcept { return impl_->write(command); }

void SimbodyArm::reset(const JointVector& q_rad) { impl_->reset(q_rad); }

void SimbodyArm::begin_trial() {
  impl_->inputs.trial_start_s = impl_->time();
  impl_->forces = {};
}

void SimbodyArm::set_payload(std::optional<Payload> payload) {
  if (payload && !(payload->mass_kg > 0.0 && payload->rod_length_m > 0.0)) {
    throw SimulationError("Payload: mass_kg and rod_length_m must be > 0");
  }
  impl_->payload = payload;
  impl_->rebuild();
}

void SimbodyArm::set_elastic_band(std::optional<ElasticBand> band) {
  if (band && !(band->stiffness_n_per_m >= 0.0 && band->rest_length_m >= 0.0)) {
    throw SimulationError("ElasticBand: stiffness_n_per_m and rest_length_m must be >= 0");
  }
  impl_->inputs.band = band;
}

void SimbodyArm::set_push(std::optional<Push> push) {
  if (push && !(push->duration_s >= 0.0)) throw SimulationError("Push: duration_s must be >= 0 s");
  if (push && !(push->frequency_hz >= 0.0 && std::isfinite(push->frequency_hz)))
    throw SimulationError("Push: frequency_hz must be >= 0 Hz (0: a step)");
  impl_->inputs.push = push;
}

void SimbodyArm::set_block(std::optional<Block> block) {
  if (block) {
    const auto& n = block->normal;
    if (std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) == 0.0 || block->stiffness_n_per_m < 0.0 ||
        block->damping_ns_per_m < 0.0 || !(block->start_s >= 0.0)) {
      throw SimulationError("Block: normal must be non-zero, stiffness, damping and start_s >= 0");
    }
  }
  impl_->inputs.block = block;
}

void SimbodyArm::set_guide(std::optional<Guide> guide) {
  if (guide && !(guide->duration_s >= 0.0 && guide->stiffness_n_per_m >= 0.0 && guide->damping_ns_per_m >= 0.0)) {
    throw SimulationError("Guide: duration_s, stiffness_n_per_m and damping_ns_per_m must be >= 0");
  }
  impl_->inputs.guide = guide;
}

double SimbodyArm::time_s() const noexcept { return impl_->time(); }
double SimbodyArm::trial_time_s() const noexcept { return impl_->time() - impl_->inputs.trial_start_s; }
double SimbodyArm::contact_force_n() const noexcept { return impl_->contact_force_n; }
double SimbodyArm::guide_force_n() const noexcept { return impl_->guide_force_n; }
const InteractionForces& SimbodyArm::interaction_forces() const noexcept { return impl_->forces; }

std::array<double, 3> SimbodyArm::end_effector_position_m() const {
  const Plant& p = *impl_->plant;
  const Vec3 x = p.bodies.links.back().findStationLocationInGround(p.state(), p.bodies.tool_point);
  return {x[0], x[1], x[2]};
}

JointVector SimbodyArm::rotor_position_rad() const noexcept {
  const Impl& m = *impl_;
  JointVector r{};
  for (std::size_t j = 0; j < m.dof; ++j) {
    r[j] = m.inputs.has_rotor(j) ? m.plant->bodies.rotor_angle_rad(m.state(), j)
                                 : m.plant->bodies.links[j].getOneQ(m.state(), 0);
  }
  return r;
}

JointVector SimbodyArm::motor_torque_nm() const noexcept { return impl_->inputs.motor_torque_nm; }

double SimbodyArm::mechanical_energy_j() const {
  SimTK::State s = impl_->state();
  impl_->plant->system.realize(s, SimTK::Stage::Dynamics);
  return impl_->plant->system.calcEnergy(s) + detail::rotor_kinetic_energy_j(impl_->inputs, impl_->plant->bodies, s);
}

std::uint64_t SimbodyArm::realizations() const noexcept {
  return impl_->plant->integrator->realizations();
}

const ArmModel& SimbodyArm::model() const noexcept { return impl_->model; }
const ArmConfig& SimbodyArm::config() const noexcept { return impl_->config; }

}  // namespace purkinje::sim
