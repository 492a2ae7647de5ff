#include "arm/cartesian_path.hpp"

#include <cmath>
#include <numbers>

#include "purkinje/types/error.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {
namespace {

std::pair<Vec3, Vec3> plane_axes(const std::string& plane) {
  if (plane == "xy") return {{1, 0, 0}, {0, 1, 0}};
  if (plane == "xz") return {{1, 0, 0}, {0, 0, 1}};
  if (plane == "yz") return {{0, 1, 0}, {0, 0, 1}};
  throw ConfigError("--plane: expected xy, xz or yz, got '" + plane + "'");
}

Vec3 along(const Vec3& c, const Vec3& u, double a, const Vec3& v, double b) {
  return {c[0] + a * u[0] + b * v[0], c[1] + a * u[1] + b * v[1], c[2] + a * u[2] + b * v[2]};
}

double minimum_jerk(double s) { return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s); }

}  // namespace

CartesianPath make_cartesian_path(const PathSpec& spec) {
  const double samples = spec.period_s / spec.sample_period_s;
  if (!(spec.period_s > 0.0) || std::abs(samples - std::round(samples)) > 1e-6 || samples < 4 || samples > 1e6)
    throw ConfigError("--period: expected a whole number (4 to 1e6) of " + std::to_string(spec.sample_period_s) +
                      " s samples, got " + std::to_string(spec.period_s) + " s");
  if (!(spec.radius_m > 0.0)) throw ConfigError("--radius: expected a radius > 0 m, got " + std::to_string(spec.radius_m));
  auto [u, v] = plane_axes(spec.plane);
  if (spec.start_hand_m && spec.shape != PathShape::kTargets) {
    const Vec3& h = *spec.start_hand_m;
    const Vec3 d = {h[0] - spec.centre_m[0], h[1] - spec.centre_m[1], h[2] - spec.centre_m[2]};
    const double du = d[0] * u[0] + d[1] * u[1] + d[2] * u[2], dv = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
    if (std::hypot(du, dv) > 1e-9) {
      // The first point's direction from the centre: -u' (circle), -v' (eight).
      const double turn = std::atan2(dv, du) - (spec.shape == PathShape::kCircle ? std::numbers::pi : -0.5 * std::numbers::pi);
      const Vec3 u0 = u, v0 = v;
      for (int k = 0; k < 3; ++k) {
        u[k] = std::cos(turn) * u0[k] + std::sin(turn) * v0[k];
        v[k] = -std::sin(turn) * u0[k] + std::cos(turn) * v0[k];
      }
    }
  }
  const std::size_t n = static_cast<std::size_t>(std::round(samples));
  const double r = spec.radius_m, pi = std::numbers::pi;
  CartesianPath out;
  out.samples_per_segment = n;
  if (spec.shape == PathShape::kTargets) {
    if (spec.targets_m.empty()) throw ConfigError("--targets: expected a file of at least one target (x y z per line)");
    out.segments = spec.targets_m.size();
    for (const Vec3& t : spec.targets_m)
      for (std::size_t k = 0; k < n; ++k) {
        const double s = 2.0 * static_cast<double>(k) / static_cast<double>(n);  // 0..1 out, 1..2 back
        const double f = minimum_jerk(s <= 1.0 ? s : 2.0 - s);
        out.points_m.push_back({spec.centre_m[0] + f * (t[0] - spec.centre_m[0]),
                                spec.centre_m[1] + f * (t[1] - spec.centre_m[1]),
                                spec.centre_m[2] + f * (t[2] - spec.centre_m[2])});
      }
    return out;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double phase = 2.0 * pi * static_cast<double>(k) / static_cast<double>(n);
    if (spec.shape == PathShape::kCircle)
      out.points_m.push_back(along(spec.centre_m, u, r * std::cos(pi + phase), v, r * std::sin(pi + phase)));
    else
      out.points_m.push_back(along(spec.centre_m, u, -0.5 * r * std::sin(2.0 * phase), v, -r * std::cos(phase)));
  }
  return out;
}

std::vector<Vec3> load_targets(const std::string& path) {
  std::vector<Vec3> targets;
  for (const JointVector& row : load_joint_samples(path, 3, 1)) targets.push_back({row[0], row[1], row[2]});
  return targets;
}

}  // namespace purkinje::app
