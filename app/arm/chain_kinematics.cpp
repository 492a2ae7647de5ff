#include "arm/chain_kinematics.hpp"

#include <cmath>
#include <utility>

namespace purkinje::app {
namespace {

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

Vec3 apply(const Mat3& a, const Vec3& v) {
  return {a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2], a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
          a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2]};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// URDF rpy: about fixed x, then y, then z: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 from_rpy(const std::array<double, 3>& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
           {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
           {-sp, cp * sr, cp * cr}}};
}

// Rodrigues: the rotation by `angle` about the unit `axis`.
Mat3 about_axis(const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), v = 1.0 - c;
  return {{{c + k[0] * k[0] * v, k[0] * k[1] * v - k[2] * s, k[0] * k[2] * v + k[1] * s},
           {k[1] * k[0] * v + k[2] * s, c + k[1] * k[1] * v, k[1] * k[2] * v - k[0] * s},
           {k[2] * k[0] * v - k[1] * s, k[2] * k[1] * v + k[0] * s, c + k[2] * k[2] * v}}};
}

}  // namespace

ChainKinematics::ChainKinematics(sim::Chain chain) : chain_(std::move(chain)) {
  for (const sim::ChainJoint& j : chain_.joints) origin_rotation_.push_back(from_rpy(j.origin_rpy_rad));
}

HandPose ChainKinematics::pose(const std::vector<double>& q) const {
  HandPose frame{{0.0, 0.0, 0.0}, {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
  for (std::size_t i = 0; i < dof(); ++i) {
    const sim::ChainJoint& j = chain_.joints[i];
    const Vec3 offset = apply(frame.rotation, j.origin_xyz_m);
    for (int k = 0; k < 3; ++k) frame.position_m[k] += offset[k];
    frame.rotation = multiply(multiply(frame.rotation, origin_rotation_[i]), about_axis(j.axis, q[i]));
  }
  const Vec3 tool = apply(frame.rotation, chain_.tool_offset_m);
  for (int k = 0; k < 3; ++k) frame.position_m[k] += tool[k];
  return frame;
}

HandPose ChainKinematics::pose_and_jacobian(const std::vector<double>& q, Jacobian& jacobian) const {
  std::vector<Vec3> axes(dof()), points(dof());
  HandPose frame{{0.0, 0.0, 0.0}, {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
  for (std::size_t i = 0; i < dof(); ++i) {
    const sim::ChainJoint& j = chain_.joints[i];
    const Vec3 offset = apply(frame.rotation, j.origin_xyz_m);
    for (int k = 0; k < 3; ++k) frame.position_m[k] += offset[k];
    frame.rotation = multiply(frame.rotation, origin_rotation_[i]);
    axes[i] = apply(frame.rotation, j.axis);  // the axis is the same before and after its own rotation
    points[i] = frame.position_m;
    frame.rotation = multiply(frame.rotation, about_axis(j.axis, q[i]));
  }
  const Vec3 tool = apply(frame.rotation, chain_.tool_offset_m);
  for (int k = 0; k < 3; ++k) frame.position_m[k] += tool[k];
  for (auto& row : jacobian) row.assign(dof(), 0.0);
  for (std::size_t i = 0; i < dof(); ++i) {
    const Vec3 arm = {frame.position_m[0] - points[i][0], frame.position_m[1] - points[i][1],
                      frame.position_m[2] - points[i][2]};
    const Vec3 linear = cross(axes[i], arm);
    for (int k = 0; k < 3; ++k) {
      jacobian[k][i] = linear[k];
      jacobian[3 + k][i] = axes[i][k];
    }
  }
  return frame;
}

Vec3 rotation_error(const Mat3& to, const Mat3& from) {
  // E = to from^T; its rotation vector from the skew part and the trace.
  Mat3 e{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[i][j] = to[i][0] * from[j][0] + to[i][1] * from[j][1] + to[i][2] * from[j][2];
  const Vec3 skew = {0.5 * (e[2][1] - e[1][2]), 0.5 * (e[0][2] - e[2][0]), 0.5 * (e[1][0] - e[0][1])};
  const double s = std::sqrt(skew[0] * skew[0] + skew[1] * skew[1] + skew[2] * skew[2]);
  const double c = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0);
  const double angle = std::atan2(s, c);
  if (s < 1e-12) return {0.0, 0.0, 0.0};  // IK's errors are small: angle near pi does not arise
  return {skew[0] * angle / s, skew[1] * angle / s, skew[2] * angle / s};
}

}  // namespace purkinje::app
