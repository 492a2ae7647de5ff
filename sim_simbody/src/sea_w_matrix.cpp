#include "sea_w_matrix.hpp"

#include <cmath>

namespace purkinje::sim::detail {

// W k = r, row by row (c = gamma h):
//   link q:     k_q - c k_u = r_q                       (qdot = u)
//   rotor:      k_th - c k_w = r_th
//               k_w - (c/J_r) (k (k_q - k_th) + b (k_u - k_w)) = r_w
//   mobilities: M k_u - c tau'(k) = M r_u, tau' = -(k + s) k_q - (b + d) k_u + k k_th + b k_w
// The link and rotor rows are solved for k_q, k_th, k_w in terms of k_u, which leaves
// (M + diag(sigma)) k_u = rhs: symmetric positive definite, Cholesky.

void SeaWMatrix::set_joints(const std::array<StiffJoint, kMaxJoints>& joints, std::size_t n_joints,
                            std::size_t n_mobilities, int u_start) {
  joints_ = joints;
  n_joints_ = n_joints;
  n_ = n_mobilities;
  u_start_ = u_start;
}

bool SeaWMatrix::factor(const double* mass_matrix, double c) {
  c_ = c;
  const std::size_t n = n_;
  for (std::size_t i = 0; i < n * n; ++i) mass_[i] = mass_matrix[i];
  std::array<double, kMaxMobilities * kMaxMobilities> s{};
  for (std::size_t i = 0; i < n * n; ++i) s[i] = mass_matrix[i];
  for (std::size_t j = 0; j < n_joints_; ++j) {
    const StiffJoint& jt = joints_[j];
    const double k = jt.stiffness_nm_per_rad, b = jt.damping_nms_per_rad;
    double sigma = c * ((k + jt.assist_slope_nm_per_rad) * c + b + jt.link_damping_nms_per_rad);
    if (jt.rotor >= 0) {
      rotor_d_[j] = 1.0 + (c * b + c * c * k) / jt.rotor_inertia_kgm2;
      rotor_beta_[j] = c * (c * k + b) / (jt.rotor_inertia_kgm2 * rotor_d_[j]);
      sigma -= c * (c * k + b) * rotor_beta_[j];
    }
    s[jt.mobility * n + jt.mobility] += sigma;
  }
  // Cholesky, lower triangle: L L^T = S.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double sum = s[i * n + j];
      for (std::size_t p = 0; p < j; ++p) sum -= cholesky_[i * n + p] * cholesky_[j * n + p];
      if (i == j) {
        if (!(sum > 0.0)) return false;
        cholesky_[i * n + i] = std::sqrt(sum);
      } else {
        cholesky_[i * n + j] = sum / cholesky_[j * n + j];
      }
    }
  }
  return true;
}

void SeaWMatrix::solve(const double* r, double* k, std::size_t ny) const {
  const std::size_t n = n_;
  const double c = c_;
  for (std::size_t i = 0; i < ny; ++i) k[i] = r[i];
  const double* r_u = r + u_start_;
  std::array<double, kMaxMobilities> rhs{};
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t p = 0; p < n; ++p) sum += mass_[i * n + p] * r_u[p];
    rhs[i] = sum;
  }
  std::array<double, kMaxJoints> alpha{};
  for (std::size_t j = 0; j < n_joints_; ++j) {
    const StiffJoint& jt = joints_[j];
    const double kk = jt.stiffness_nm_per_rad;
    double extra = -(kk + jt.assist_slope_nm_per_rad) * r[jt.q];
    if (jt.rotor >= 0) {
      const double r_th = r[jt.rotor], r_w = r[jt.rotor + 1];
      alpha[j] = (r_w + c * kk * (r[jt.q] - r_th) / jt.rotor_inertia_kgm2) / rotor_d_[j];
      extra += kk * r_th + (c * kk + jt.damping_nms_per_rad) * alpha[j];
    }
    rhs[jt.mobility] += c * extra;
  }
  // L L^T k_u = rhs.
  for (std::size_t i = 0; i < n; ++i) {
    double sum = rhs[i];
    for (std::size_t p = 0; p < i; ++p) sum -= cholesky_[i * n + p] * rhs[p];
    rhs[i] = sum / cholesky_[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    double sum = rhs[i];
    for (std::size_t p = i + 1; p < n; ++p) sum -= cholesky_[p * n + i] * rhs[p];
    rhs[i] = sum / cholesky_[i * n + i];
  }
  double* k_u = k + u_start_;
  for (std::size_t i = 0; i < n; ++i) k_u[i] = rhs[i];
  for (std::size_t j = 0; j < n_joints_; ++j) {
    const StiffJoint& jt = joints_[j];
    const double ku = k_u[jt.mobility];
    k[jt.q] = r[jt.q] + c * ku;
    if (jt.rotor >= 0) {
      const double kw = alpha[j] + rotor_beta_[j] * ku;
      k[jt.rotor + 1] = kw;
      k[jt.rotor] = r[jt.rotor] + c * kw;
    }
  }
}

}  // namespace purkinje::sim::detail
