#include "sea_force.hpp"

#include <cmath>

#include "purkinje/types/error.hpp"
#include "simbody_chain.hpp"

namespace purkinje::sim::detail {

using SimTK::Vec3;

namespace {

// The band pulls only when stretched past its rest length (a band goes slack).
double band_stretch_m(const ElasticBand& band, const Vec3& p_ee, Vec3& direction) {
  const Vec3 d = p_ee - to_vec3(band.anchor_m);
  const double length = d.norm();
  if (length <= band.rest_length_m || length == 0.0) return 0.0;
  direction = d / length;
  return length - band.rest_length_m;
}

double block_depth_m(const Block& block, const Vec3& p_ee, Vec3& normal) {
  normal = SimTK::UnitVec3(to_vec3(block.normal)).asVec3();
  return -SimTK::dot(p_ee - to_vec3(block.point_m), normal);
}

// Whether trial time t lies in the window [start_s, start_s + duration_s).
bool in_window(double start_s, double duration_s, double t) { return t >= start_s && t < start_s + duration_s; }

}  // namespace

double spring_torque_nm(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s,
                        std::size_t j) {
  if (!in.has_rotor(j)) return in.motor_torque_nm[j];
  const double deflection = bodies.rotor_angle_rad(s, j) - s.getQ(bodies.matter_index)[bodies.link_qu[j]];
  return in.sea[j].stiffness_nm_per_rad * deflection;
}

double joint_friction_on_link_nm(const ActuatorInputs& in, std::size_t j, double qdot_rad_s) {
  return -friction_torque_nm(in.friction[j], qdot_rad_s);
}

double joint_load_energy_j(const ActuatorInputs& in, std::size_t j, double q_rad) {
  return in.friction[j].offset_nm * q_rad;
}

double rotor_kinetic_energy_j(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s) {
  double energy_j = 0.0;
  for (std::size_t j = 0; j < in.dof; ++j) {
    if (!in.has_rotor(j)) continue;
    const double rate = bodies.rotor_rate_rad_s(s, j);
    energy_j += 0.5 * in.sea[j].rotor_inertia_kgm2 * rate * rate;
  }
  return energy_j;
}

bool push_acts(const ActuatorInputs& in, const SimTK::State& s) {
  if (!in.push) return false;
  return in_window(in.push->start_s, in.push->duration_s, s.getTime() - in.trial_start_s);
}

Vec3 push_force_n(const ActuatorInputs& in, const SimTK::State& s) {
  if (!push_acts(in, s)) return Vec3(0.0);
  const Vec3 force_n = to_vec3(in.push->force_n);
  if (in.push->frequency_hz <= 0.0) return force_n;
  const double t_s = s.getTime() - in.trial_start_s - in.push->start_s;
  return std::sin(2.0 * SimTK::Pi * in.push->frequency_hz * t_s) * force_n;
}

Vec3 block_force_n(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s) {
  if (!in.block || s.getTime() - in.trial_start_s < in.block->start_s) return Vec3(0.0);
  const auto& ee = bodies.links.back();
  Vec3 n;
  const double depth = block_depth_m(*in.block, ee.findStationLocationInGround(s, bodies.tool_point), n);
  if (depth <= 0.0) return Vec3(0.0);
  const double approach_m_s = -SimTK::dot(ee.findStationVelocityInGround(s, bodies.tool_point), n);
  // A wall pushes and never pulls: clip the damper's pull when the tool leaves fast.
  const double push_n = in.block->stiffness_n_per_m * depth + in.block->damping_ns_per_m * approach_m_s;
  return push_n > 0.0 ? push_n * n : Vec3(0.0);
}

Vec3 guide_pull_n(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s) {
  if (!in.guide) return Vec3(0.0);
  const Guide& g = *in.guide;
  const double t = s.getTime() - in.trial_start_s;
  if (!in_window(g.start_s, g.duration_s, t)) return Vec3(0.0);  // the person lets go after
  // Inside the window the hand moves from from_m to to_m at constant speed.
  const Vec3 path_m = to_vec3(g.to_m) - to_vec3(g.from_m);
  const Vec3 hand_m = to_vec3(g.from_m) + ((t - g.start_s) / g.duration_s) * path_m;
  const Vec3 hand_m_s = path_m / g.duration_s;
  const auto& ee = bodies.links.back();
  return g.stiffness_n_per_m * (hand_m - ee.findStationLocationInGround(s, bodies.tool_point)) +
         g.damping_ns_per_m * (hand_m_s - ee.findStationVelocityInGround(s, bodies.tool_point));
}

GuidePower guide_power_w(const ActuatorInputs& in, const ArmBodies& bodies, const SimTK::State& s) {
  const Vec3 pull_n = guide_pull_n(in, bodies, s);
  if (pull_n == Vec3(0.0)) return {};
  const Vec3 hand_m_s = (to_vec3(in.guide->to_m) - to_vec3(in.guide->from_m)) / in.guide->duration_s;
  const Vec3 tool_m_s = bodies.links.back().findStationVelocityInGround(s, bodies.tool_point);
  return {SimTK::dot(pull_n, hand_m_s), SimTK::dot(pull_n, tool_m_s)};
}

void ArmBodies::index_coordinates(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) {
  matter_index = matter.getMySubsystemIndex();
  for (std::size_t j = 0; j < links.size(); ++j) {
    link_qu[j] = links[j].getFirstQIndex(s);
    // One index serves q and u only while every Pin's q and u slots coincide.
    if (links[j].getFirstUIndex(s) != link_qu[j])
      throw SimulationError("ArmBodies: a link's q and u indices differ (one index serves both only on Pin joints)");
  }
}

std::array<StiffJoint, kMaxJoints> stiff_joints(const ActuatorInputs& in, const ArmBodies& bodies,
                                                const SimTK::State& s) {
  std::array<StiffJoint, kMaxJoints> joints{};
  const int q0 = s.getQStart(bodies.matter_index), u0 = s.getUStart(bodies.matter_index);
  const int z0 = s.getZStart() + s.getZStart(bodies.force_index);
  for (std::size_t j = 0; j < in.dof; ++j) {
    StiffJoint& jt = joints[j];
    jt.q = q0 + bodies.link_qu[j];
    jt.mobility = u0 + bodies.link_qu[j];
    jt.link_damping_nms_per_rad =
        in.link_damping_nms_per_rad[j] + friction_slope_nms_per_rad(in.friction[j], s.getU()[jt.mobility]);
    if (static_cast<int>(j) == in.assist_index) jt.assist_slope_nm_per_rad = in.assist.slope_nm_per_rad;
    if (!in.has_rotor(j)) continue;
    jt.rotor = z0 + bodies.rotor_z[j];
    jt.stiffness_nm_per_rad = in.sea[j].stiffness_nm_per_rad;
    jt.damping_nms_per_rad = in.sea[j].damping_nms_per_rad;
    jt.rotor_inertia_kgm2 = in.sea[j].rotor_inertia_kgm2;
  }
  return joints;
}

void SeaForce::realizeTopology(SimTK::State& s) const {
  int count = 0;
  for (std::size_t j = 0; j < in_->dof; ++j) {
    bodies_->rotor_z[j] = in_->has_rotor(j) ? 2 * count++ : -1;
  }
  bodies_->force_index = forces_->getMySubsystemIndex();
  if (count == 0) return;
  const SimTK::ZIndex first = forces_->allocateZ(s, SimTK::Vector(2 * count, 0.0));
  for (std::size_t j = 0; j < in_->dof; ++j) {
    if (bodies_->rotor_z[j] >= 0) bodies_->rotor_z[j] += first;
  }
}

void SeaForce::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                         SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                         SimTK::Vector& mobility_forces) const {
  const ActuatorInputs& in = *in_;
  const ArmBodies& b = *bodies_;
  const SimTK::Vector& q_all = s.getQ(b.matter_index);
  const SimTK::Vector& u_all = s.getU(b.matter_index);
  const SimTK::Vector& z = s.getZ(b.force_index);
  SimTK::Vector& zdot = s.updZDot(b.force_index);
  for (std::size_t j = 0; j < in.dof; ++j) {
    const int l = b.link_qu[j];
    const double q = q_all[l];
    const double qdot = u_all[l];
    double link_torque = -in.link_damping_nms_per_rad[j] * qdot + joint_friction_on_link_nm(in, j, qdot);
    if (in.has_rotor(j)) {
      const int r = b.rotor_z[j];
      const double sea_torque = in.sea[j].stiffness_nm_per_rad * (z[r] - q) +
                                in.sea[j].damping_nms_per_rad * (z[r + 1] - qdot);
      link_torque += sea_torque;
      zdot[r] = z[r + 1];
      zdot[r + 1] = (in.motor_torque_nm[j] - sea_torque) / in.sea[j].rotor_inertia_kgm2;
    } else {
      link_torque += in.motor_torque_nm[j];
    }
    if (static_cast<int>(j) == in.assist_index) {
      link_torque -= in.assist.offset_nm + in.assist.slope_nm_per_rad * q;
    }
    mobility_forces[l] += link_torque;
  }

  const auto& ee = b.links.back();
  if (in.band || in.push || in.block) {
    Vec3 force_n(0.0);
    if (in.band) {
      Vec3 direction;
      const double stretch = band_stretch_m(*in.band, ee.findStationLocationInGround(s, b.tool_point), direction);
      force_n -= in.band->stiffness_n_per_m * stretch * direction;
    }
    force_n += push_force_n(in, s);
    force_n += block_force_n(in, b, s);
    ee.applyForceToBodyPoint(s, b.tool_point, force_n, body_forces);
  }
  // Last and on its own, as when the guide was a Simbody force of its own: the same sums.
  if (in.guide) ee.applyForceToBodyPoint(s, b.tool_point, guide_pull_n(in, b, s), body_forces);
}

SimTK::Real SeaForce::calcPotentialEnergy(const SimTK::State& s) const {
  const ActuatorInputs& in = *in_;
  const ArmBodies& b = *bodies_;
  double energy_j = 0.0;
  for (std::size_t j = 0; j < in.dof; ++j) {
    const double q = b.links[j].getOneQ(s, 0);
    energy_j += joint_load_energy_j(in, j, q);
    if (in.has_rotor(j)) {
      const double deflection = b.rotor_angle_rad(s, j) - q;
      energy_j += 0.5 * in.sea[j].stiffness_nm_per_rad * deflection * deflection;
    }
    if (static_cast<int>(j) == in.assist_index) {
      energy_j += in.assist.offset_nm * q + 0.5 * in.assist.slope_nm_per_rad * q * q;
    }
  }
  const auto& ee = b.links.back();
  if (in.band) {
    Vec3 direction;
    const double stretch = band_stretch_m(*in.band, ee.findStationLocationInGround(s, b.tool_point), direction);
    energy_j += 0.5 * in.band->stiffness_n_per_m * stretch * stretch;
  }
  if (in.block) {
    Vec3 n;
    const double depth = block_depth_m(*in.block, ee.findStationLocationInGround(s, b.tool_point), n);
    if (depth > 0.0) energy_j += 0.5 * in.block->stiffness_n_per_m * depth * depth;
  }
  return energy_j;
}

}  // namespace purkinje::sim::detail
