#include "purkinje/sim/arm_model.hpp"

#include <array>
#include <stdexcept>

#include "purkinje/types/error.hpp"
#include "simbody_chain.hpp"

namespace purkinje::sim {

using SimTK::SpatialVec;
using SimTK::Vec3;

struct ArmModel::Impl {
  Chain chain;
  AssistSpring assist;
  std::vector<JointFriction> friction;  // empty or one per joint
  int assist_index = -1;  // joint the assist spring acts on, -1 = none
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::vector<SimTK::MobilizedBody::Pin> links;
  // One state and scratch vectors, sized here, so calls do not allocate.
  mutable SimTK::State state;
  mutable SimTK::Vector mobility_forces;
  mutable SimTK::Vector udot;
  mutable SimTK::Vector residual;
  mutable SimTK::Vector_<SpatialVec> body_forces;
  // Each pin's frames as add_chain builds them: F in the parent link, the link in M.
  std::array<SimTK::Transform, kMaxJoints> X_PF, X_MB;

  Impl(const Chain& c, const AssistSpring& a, std::vector<JointFriction> f)
      : chain(c), assist(a), friction(std::move(f)) {
    if (chain.joints.empty() || chain.joints.size() > kMaxJoints) {
      throw SimulationError("ArmModel: the chain must have 1.." + std::to_string(kMaxJoints) +
                                  " joints, it has " + std::to_string(chain.joints.size()));
    }
    if (!friction.empty() && friction.size() != chain.joints.size()) {
      throw SimulationError("ArmModel: friction must be empty or one entry per joint (" +
                                  std::to_string(chain.joints.size()) + "), got " + std::to_string(friction.size()));
    }
    if (assist.enabled) {
      for (std::size_t i = 0; i < chain.joints.size(); ++i) {
        if (chain.joints[i].name == assist.joint) assist_index = static_cast<int>(i);
      }
      if (assist_index < 0) {
        throw SimulationError("ArmModel: s1_assist.joint '" + assist.joint +
                                    "' is not in the chain (disable the assist spring or name a chain joint)");
      }
    }
    links = detail::add_chain(matter, chain);
    for (std::size_t i = 0; i < chain.joints.size(); ++i) {
      X_PF[i] = detail::joint_inboard_frame(chain.joints[i]);
      X_MB[i] = ~detail::joint_outboard_frame(chain.joints[i]);
    }
    system.realizeTopology();
    state = system.getDefaultState();
    const int nu = state.getNU();
    mobility_forces.resize(nu);
    udot.resize(nu);
    residual.resize(nu);
    body_forces.resize(matter.getNumBodies());
  }

  std::size_t dof() const { return chain.joints.size(); }

  void set_q(const JointVector& q) const {
    for (std::size_t i = 0; i < dof(); ++i) links[i].setOneQ(state, 0, q[i]);
  }

  void set_u(const JointVector& u) const {
    for (std::size_t i = 0; i < dof(); ++i) links[i].setOneU(state, 0, u[i]);
  }

  void fill_gravity_forces() const {
    body_forces.setToZero();
    for (const auto& link : links) {
      const Vec3 weight_n(0.0, 0.0, -kGravity_m_s2 * link.getBodyMass(state));
      link.applyForceToBodyPoint(state, link.getBodyMassCenterStation(state), weight_n, body_forces);
    }
  }

  double friction_nm(std::size_t i, double qdot) const {
    return friction.empty() ? 0.0 : friction_torque_nm(friction[i], qdot);
  }

  double assist_nm(const JointVector& q) const {
    return -(assist.offset_nm + assist.slope_nm_per_rad * q[static_cast<std::size_t>(assist_index)]);
  }
};

ArmModel::ArmModel(const Chain& chain, const AssistSpring& assist, std::vector<JointFriction> friction)
    : impl_(std::make_unique<Impl>(chain, assist, std::move(friction))) {}
ArmModel::~ArmModel() = default;
ArmModel::ArmModel(ArmModel&&) noexcept = default;
ArmModel& ArmModel::operator=(ArmModel&&) noexcept = default;

std::size_t ArmModel::dof() const noexcept { return impl_->dof(); }
const Chain& ArmModel::chain() const noexcept { return impl_->chain; }
const AssistSpring& ArmModel::assist_spring() const noexcept { return impl_->assist; }
JointFriction ArmModel::joint_friction(std::size_t joint) const noexcept {
  return impl_->friction.empty() ? JointFriction{} : impl_->friction[joint];
}

JointVector ArmModel::inverse_dynamics_nm(const JointVector& q_rad, const JointVector& qdot_rad_s,
                                          const JointVector& qddot_rad_s2) const {
  Impl& m = *impl_;
  m.set_q(q_rad);
  m.set_u(qdot_rad_s);
  m.system.realize(m.state, SimTK::Stage::Velocity);
  m.fill_gravity_forces();
  m.mobility_forces.setToZero();
  for (std::size_t i = 0; i < m.dof(); ++i) m.udot[static_cast<int>(i)] = qddot_rad_s2[i];
  m.matter.calcResidualForceIgnoringConstraints(m.state, m.mobility_forces, m.body_forces, m.udot,
                                                m.residual);
  JointVector tau{};
  for (std::size_t i = 0; i < m.dof(); ++i) {
    tau[i] = m.residual[static_cast<int>(i)] + m.chain.joints[i].damping_nms_per_rad * qdot_rad_s[i] +
             m.friction_nm(i, qdot_rad_s[i]);
  }
  if (m.assist_index >= 0) tau[static_cast<std::size_t>(m.assist_index)] -= m.assist_nm(q_rad);
  return tau;
}

// Closed form on the chain's own frames, no Simbody realization: the holding torque is asked
// for at every PID tick of POSITION mode, where a Position realization and the inverse-dynamics
// pass cost more than an evaluation of the whole arm. G_i = -a_i . sum_{b >= i} (c_b - p_i) x m_b g
// over the links outboard of joint i (axis a_i through p_i, mass centres c_b), base frame.
JointVector ArmModel::gravity_torque_nm(const JointVector& q_rad) const {
  const Impl& m = *impl_;
  const std::size_t n = m.dof();
  std::array<Vec3, kMaxJoints> axis, point, com;
  SimTK::Transform X_GP;  // the parent link in the base frame
  for (std::size_t i = 0; i < n; ++i) {
    const SimTK::Transform X_GF = X_GP * m.X_PF[i];
    axis[i] = X_GF.R().z().asVec3();
    point[i] = X_GF.p();
    const SimTK::Transform X_GB = X_GF * SimTK::Transform(SimTK::Rotation(q_rad[i], SimTK::ZAxis)) * m.X_MB[i];
    com[i] = X_GB * detail::to_vec3(m.chain.joints[i].lumped.com_m);
    X_GP = X_GB;
  }
  JointVector tau{};
  Vec3 weight_n(0.0), moment_nm(0.0);  // of the links outboard, about the base origin
  for (std::size_t i = n; i-- > 0;) {
    const Vec3 w(0.0, 0.0, -kGravity_m_s2 * m.chain.joints[i].lumped.mass_kg);
    weight_n += w;
    moment_nm += SimTK::cross(com[i], w);
    tau[i] = -SimTK::dot(axis[i], moment_nm - SimTK::cross(point[i], weight_n));
  }
  return tau;
}

JointVector ArmModel::assist_torque_nm(const JointVector& q_rad) const {
  JointVector tau{};
  if (impl_->assist_index >= 0) tau[static_cast<std::size_t>(impl_->assist_index)] = impl_->assist_nm(q_rad);
  return tau;
}

JointVector ArmModel::holding_torque_nm(const JointVector& q_rad) const {
  JointVector tau = gravity_torque_nm(q_rad);
  for (std::size_t i = 0; i < impl_->dof(); ++i) tau[i] += impl_->friction_nm(i, 0.0);
  if (impl_->assist_index >= 0) tau[static_cast<std::size_t>(impl_->assist_index)] -= impl_->assist_nm(q_rad);
  return tau;
}

double ArmModel::potential_energy_j(const JointVector& q_rad) const {
  Impl& m = *impl_;
  m.set_q(q_rad);
  m.system.realize(m.state, SimTK::Stage::Position);
  double energy_j = 0.0;
  for (const auto& link : m.links) {
    energy_j += link.getBodyMass(m.state) * kGravity_m_s2 * link.findMassCenterLocationInGround(m.state)[2];
  }
  return energy_j;
}

std::array<double, 3> ArmModel::end_effector_position_m(const JointVector& q_rad) const {
  Impl& m = *impl_;
  m.set_q(q_rad);
  m.system.realize(m.state, SimTK::Stage::Position);
  const Vec3 p = m.links.back().findStationLocationInGround(m.state, detail::to_vec3(m.chain.tool_offset_m));
  return {p[0], p[1], p[2]};
}

}  // namespace purkinje::sim
