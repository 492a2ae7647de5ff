#include "purkinje/sim/dynamics_regressor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "purkinje/sim/arm_model.hpp"
#include "purkinje/types/error.hpp"
#include "simbody_chain.hpp"

namespace purkinje::sim {

using SimTK::Vec3;

LinkParameters link_parameters(const Inertial& in) {
  const double m = in.mass_kg;
  const Vec3 c = detail::to_vec3(in.com_m);
  const auto& I = in.inertia_com_kgm2;
  // Parallel axes: I_origin = I_com + m (|c|^2 1 - c c^T).
  const double cc = SimTK::dot(c, c);
  return {m,
          m * c[0],
          m * c[1],
          m * c[2],
          I[0] + m * (cc - c[0] * c[0]),
          I[1] + m * (cc - c[1] * c[1]),
          I[2] + m * (cc - c[2] * c[2]),
          I[3] - m * c[0] * c[1],
          I[4] - m * c[0] * c[2],
          I[5] - m * c[1] * c[2]};
}

Inertial inertial_from_parameters(const LinkParameters& pi) {
  Inertial in;
  const double m = pi[0];
  in.mass_kg = m;
  const Vec3 c = Vec3(pi[1], pi[2], pi[3]) / m;
  in.com_m = {c[0], c[1], c[2]};
  const double cc = SimTK::dot(c, c);
  in.inertia_com_kgm2 = {pi[4] - m * (cc - c[0] * c[0]), pi[5] - m * (cc - c[1] * c[1]),
                         pi[6] - m * (cc - c[2] * c[2]), pi[7] + m * c[0] * c[1],
                         pi[8] + m * c[0] * c[2], pi[9] + m * c[1] * c[2]};
  return in;
}

struct DynamicsRegressor::Impl {
  Chain chain;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::vector<SimTK::MobilizedBody::Pin> links;
  mutable SimTK::State state;
  mutable SimTK::Vector udot;
  mutable SimTK::Vector_<SimTK::SpatialVec> accel;

  explicit Impl(const Chain& c) : chain(c) {
    if (chain.joints.empty() || chain.joints.size() > kMaxJoints)
      throw SimulationError("DynamicsRegressor: the chain must have 1.." + std::to_string(kMaxJoints) +
                                  " joints, it has " + std::to_string(chain.joints.size()));
    links = detail::add_chain(matter, chain);
    system.realizeTopology();
    state = system.getDefaultState();
    udot.resize(state.getNU());
    accel.resize(matter.getNumBodies());
  }
};

DynamicsRegressor::DynamicsRegressor(const Chain& chain) : impl_(std::make_unique<Impl>(chain)) {}
DynamicsRegressor::~DynamicsRegressor() = default;
DynamicsRegressor::DynamicsRegressor(DynamicsRegressor&&) noexcept = default;
DynamicsRegressor& DynamicsRegressor::operator=(DynamicsRegressor&&) noexcept = default;

std::size_t DynamicsRegressor::dof() const noexcept { return impl_->chain.joints.size(); }

// Body i needs, from whatever holds it, the wrench (about its origin o_i, in its frame)
//   F = m (a_o - g) + alpha x h + w x (w x h)
//   M = I_o alpha + w x (I_o w) + h x (a_o - g),      h = m c,
// linear in (m, h, I_o). Joint j (axis z_j through o_j, j <= i) carries z_j . (M + (o_i - o_j) x F)
// of it, and F's part is (z_j x (o_i - o_j)) . F.
void DynamicsRegressor::evaluate(const JointVector& q, const JointVector& qdot, const JointVector& qddot,
                                 double* rows) const {
  Impl& m = *impl_;
  const std::size_t n = dof(), cols = columns();
  for (std::size_t i = 0; i < n; ++i) {
    m.links[i].setOneQ(m.state, 0, q[i]);
    m.links[i].setOneU(m.state, 0, qdot[i]);
    m.udot[static_cast<int>(i)] = qddot[i];
  }
  m.system.realize(m.state, SimTK::Stage::Velocity);
  m.matter.calcBodyAccelerationFromUDot(m.state, m.udot, m.accel);
  std::fill(rows, rows + n * cols, 0.0);

  std::array<Vec3, kMaxJoints> axis_g, origin_g;
  for (std::size_t j = 0; j < n; ++j) {
    const SimTK::Transform& X = m.links[j].getBodyTransform(m.state);
    axis_g[j] = X.R() * detail::to_vec3(m.chain.joints[j].axis);
    origin_g[j] = X.p();
  }
  const Vec3 gravity(0.0, 0.0, -kGravity_m_s2);
  const Vec3 unit[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  // I_o as I v for the six entries Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
  const auto inertia_times = [](std::size_t k, const Vec3& v) {
    switch (k) {
      case 0: return Vec3(v[0], 0, 0);
      case 1: return Vec3(0, v[1], 0);
      case 2: return Vec3(0, 0, v[2]);
      case 3: return Vec3(v[1], v[0], 0);
      case 4: return Vec3(v[2], 0, v[0]);
      default: return Vec3(0, v[2], v[1]);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const SimTK::Transform& X = m.links[i].getBodyTransform(m.state);
    const SimTK::Rotation& R = X.R();
    const SimTK::SpatialVec& V = m.links[i].getBodyVelocity(m.state);
    const SimTK::SpatialVec& A = m.accel[m.links[i].getMobilizedBodyIndex()];
    const Vec3 w = ~R * V[0], alpha = ~R * A[0], a = ~R * (A[1] - gravity);
    for (std::size_t j = 0; j <= i; ++j) {
      const Vec3 z = ~R * axis_g[j];
      const Vec3 e = z % (~R * (X.p() - origin_g[j]));
      double* row = rows + j * cols + kParametersPerLink * i;
      row[0] = SimTK::dot(e, a);
      for (std::size_t k = 0; k < 3; ++k) {
        const Vec3& h = unit[k];
        row[1 + k] = SimTK::dot(e, alpha % h + w % (w % h)) + SimTK::dot(z, h % a);
      }
      for (std::size_t k = 0; k < 6; ++k)
        row[4 + k] = SimTK::dot(z, inertia_times(k, alpha) + w % inertia_times(k, w));
    }
  }
}

}  // namespace purkinje::sim
