#include "arm/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace purkinje::app {
namespace {

// Solves the symmetric positive definite A x = b (A n x n, row-major) by Gaussian elimination
// with partial pivoting; n <= 6.
std::vector<double> solve_linear(std::vector<double> a, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[pivot * n + c])) pivot = r;
    for (std::size_t k = 0; k < n; ++k) std::swap(a[c * n + k], a[pivot * n + k]);
    std::swap(b[c], b[pivot]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      for (std::size_t k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(n);
  for (std::size_t r = n; r-- > 0;) {
    double s = b[r];
    for (std::size_t k = r + 1; k < n; ++k) s -= a[r * n + k] * x[k];
    x[r] = s / a[r * n + r];
  }
  return x;
}

// dq = W J^T (J W J^T + lambda^2 1)^-1 e over the task's rows; W zeroes the joints held at a limit.
std::vector<double> damped_step(const Jacobian& j, std::size_t rows, const std::vector<double>& e,
                                const std::vector<double>& weight, double lambda) {
  const std::size_t n = weight.size();
  std::vector<double> a(rows * rows, 0.0);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < rows; ++c) {
      double s = r == c ? lambda * lambda : 0.0;
      for (std::size_t k = 0; k < n; ++k) s += j[r][k] * weight[k] * j[c][k];
      a[r * rows + c] = s;
    }
  const std::vector<double> y = solve_linear(std::move(a), e);
  std::vector<double> dq(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t r = 0; r < rows; ++r) dq[k] += weight[k] * j[r][k] * y[r];
  return dq;
}

constexpr double kMaxStepRad = 0.2;

double norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

InverseKinematics::InverseKinematics(const ChainKinematics& kinematics, std::vector<double> rest_rad, IkOptions options)
    : kinematics_(kinematics), rest_rad_(std::move(rest_rad)), options_(options) {
  for (const sim::ChainJoint& j : kinematics_.chain().joints) {
    lower_rad_.push_back(j.lower_rad + options_.limit_margin_rad);
    upper_rad_.push_back(j.upper_rad - options_.limit_margin_rad);
  }
}

IkResult InverseKinematics::solve(const IkTarget& target, const std::vector<double>& seed) const {
  const std::size_t n = kinematics_.dof(), rows = options_.hold_orientation ? 6 : 3;
  IkResult out;
  out.q_rad = seed;
  std::vector<double> weight(n, 1.0);
  Jacobian jac;
  auto error_at = [&](const std::vector<double>& q) {
    const HandPose pose = kinematics_.pose_and_jacobian(q, jac);
    std::vector<double> e(rows);
    for (int k = 0; k < 3; ++k) e[k] = target.position_m[k] - pose.position_m[k];
    if (rows == 6) {
      const Vec3 w = rotation_error(target.rotation, pose.rotation);
      for (int k = 0; k < 3; ++k) e[3 + k] = w[k];
    }
    return e;
  };
  // A joint at a limit that the step would push further out is held there (its column dropped),
  // and no joint moves more than kMaxStepRad per step, so the linearisation stays near.
  auto step_within_limits = [&](std::vector<double>& q, const std::vector<double>& e) {
    std::fill(weight.begin(), weight.end(), 1.0);
    std::vector<double> dq = damped_step(jac, rows, e, weight, options_.damping);
    bool held = false;
    for (std::size_t k = 0; k < n; ++k)
      if ((q[k] <= lower_rad_[k] && dq[k] < 0.0) || (q[k] >= upper_rad_[k] && dq[k] > 0.0)) weight[k] = 0.0, held = true;
    if (held) dq = damped_step(jac, rows, e, weight, options_.damping);
    double largest = 0.0;
    for (double d : dq) largest = std::max(largest, std::abs(d));
    const double scale = largest > kMaxStepRad ? kMaxStepRad / largest : 1.0;
    for (std::size_t k = 0; k < n; ++k) q[k] = std::clamp(q[k] + scale * dq[k], lower_rad_[k], upper_rad_[k]);
  };
  // The null-space pull: z minus its task-space part, J^T (J J^T + lambda^2)^-1 J z.
  std::vector<double> e = error_at(out.q_rad);
  std::vector<double> z(n), jz(rows, 0.0);
  for (std::size_t k = 0; k < n; ++k) z[k] = options_.rest_pull * (rest_rad_[k] - out.q_rad[k]);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t k = 0; k < n; ++k) jz[r] += jac[r][k] * z[k];
  const std::vector<double> task_part = damped_step(jac, rows, jz, weight, options_.damping);
  for (std::size_t k = 0; k < n; ++k) z[k] -= task_part[k];
  for (std::size_t k = 0; k < n; ++k) out.q_rad[k] = std::clamp(out.q_rad[k] + z[k], lower_rad_[k], upper_rad_[k]);

  for (out.iterations = 0;; ++out.iterations) {
    e = error_at(out.q_rad);
    out.position_error_m = norm3(e.data());
    out.orientation_error_rad = rows == 6 ? norm3(e.data() + 3) : 0.0;
    if ((out.position_error_m <= options_.position_tolerance_m &&
         out.orientation_error_rad <= options_.orientation_tolerance_rad) ||
        out.iterations >= options_.max_iterations)
      return out;
    step_within_limits(out.q_rad, e);
  }
}

}  // namespace purkinje::app
