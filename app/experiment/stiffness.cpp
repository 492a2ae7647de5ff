#include "experiment/stiffness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace purkinje::app {

namespace {

Matrix zeros(std::size_t n) { return Matrix(n, std::vector<double>(n, 0.0)); }

// The inverse by Gauss-Jordan with partial pivoting; false when singular against the matrix's size.
bool invert(Matrix a, Matrix& inverse) {
  const std::size_t n = a.size();
  inverse = zeros(n);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    inverse[i][i] = 1.0;
    for (double x : a[i]) scale = std::max(scale, std::abs(x));
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    if (!(std::abs(a[pivot][c]) > 1e-12 * scale)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(inverse[c], inverse[pivot]);
    const double d = a[c][c];
    for (std::size_t k = 0; k < n; ++k) a[c][k] /= d, inverse[c][k] /= d;
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c || a[r][c] == 0.0) continue;
      const double f = a[r][c];
      for (std::size_t k = 0; k < n; ++k) a[r][k] -= f * a[c][k], inverse[r][k] -= f * inverse[c][k];
    }
  }
  return true;
}

// sum_p u[p][i] v[p][j]: U^T V with probes as rows.
Matrix outer_sum(const Matrix& u, const Matrix& v, std::size_t n) {
  Matrix m = zeros(n);
  for (std::size_t p = 0; p < u.size(); ++p)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) m[i][j] += u[p][i] * v[p][j];
  return m;
}

Matrix multiply(const Matrix& a, const Matrix& b) {
  const std::size_t n = a.size();
  Matrix m = zeros(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < n; ++j) m[i][j] += a[i][k] * b[k][j];
  return m;
}

}  // namespace

SymmetricEigen symmetric_eigen(Matrix a) {
  const std::size_t n = a.size();
  Matrix v = zeros(n);
  for (std::size_t i = 0; i < n; ++i) v[i][i] = 1.0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, all = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) (i == j ? all : off) += a[i][j] * a[i][j];
    if (off <= 1e-30 * (all + off)) break;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        if (a[p][q] == 0.0) continue;
        // The rotation that zeroes a[p][q] (Golub & Van Loan, Alg. 8.4.1).
        const double tau = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (tau >= 0.0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = t * c;
        for (std::size_t k = 0; k < n; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return a[x][x] < a[y][y]; });
  SymmetricEigen out;
  for (std::size_t i : order) {
    out.values.push_back(a[i][i]);
    std::vector<double> column(n);
    for (std::size_t k = 0; k < n; ++k) column[k] = v[k][i];
    out.vectors.push_back(std::move(column));
  }
  return out;
}

StiffnessEstimate cartesian_stiffness(const Matrix& forces_n, const Matrix& deflections_m) {
  StiffnessEstimate e;
  if (forces_n.empty() || forces_n.size() != deflections_m.size()) return e;
  const std::size_t n = forces_n[0].size();
  Matrix inverse;
  if (forces_n.size() < n || !invert(outer_sum(deflections_m, deflections_m, n), inverse)) return e;
  const Matrix k = multiply(outer_sum(forces_n, deflections_m, n), inverse);  // F D^T (D D^T)^-1
  e.matrix = zeros(n);
  double norm = 0.0, skew = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      e.matrix[i][j] = 0.5 * (k[i][j] + k[j][i]);
      norm += k[i][j] * k[i][j];
      skew += (k[i][j] - k[j][i]) * (k[i][j] - k[j][i]);
    }
  e.asymmetry = norm > 0.0 ? std::sqrt(skew / norm) : 0.0;
  SymmetricEigen eig = symmetric_eigen(e.matrix);
  e.eigenvalues = eig.values;
  e.least_stiff_direction = eig.vectors[0];
  e.valid = true;
  return e;
}

std::vector<double> joint_stiffness(const Matrix& torques_nm, const Matrix& deflections_rad) {
  const std::size_t joints = torques_nm.empty() ? 0 : torques_nm[0].size();
  std::vector<double> k(joints, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < joints; ++j) {
    double td = 0.0, dd = 0.0;
    for (std::size_t p = 0; p < torques_nm.size() && p < deflections_rad.size(); ++p) {
      td += torques_nm[p][j] * deflections_rad[p][j];
      dd += deflections_rad[p][j] * deflections_rad[p][j];
    }
    if (dd > 0.0) k[j] = td / dd;
  }
  return k;
}

double mean_deflection(const std::vector<double>& x, const std::vector<double>& baseline, std::size_t first,
                       std::size_t last) {
  last = std::min({last, x.size(), baseline.size()});
  if (first >= last) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t k = first; k < last; ++k) sum += x[k] - baseline[k];
  return sum / static_cast<double>(last - first);
}

double amplitude_at(const std::vector<double>& v, double period_s, double frequency_hz, std::size_t first,
                    std::size_t last) {
  last = std::min(last, v.size());
  if (first + 3 > last) return std::numeric_limits<double>::quiet_NaN();
  // Normal equations of v ~ a sin(w t) + b cos(w t) + c: 3x3, symmetric.
  Matrix n = zeros(3);
  std::vector<double> r(3, 0.0);
  const double w = 2.0 * M_PI * frequency_hz;
  for (std::size_t k = first; k < last; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const double basis[3] = {std::sin(w * t), std::cos(w * t), 1.0};
    for (int i = 0; i < 3; ++i) {
      r[i] += basis[i] * v[k];
      for (int j = 0; j < 3; ++j) n[i][j] += basis[i] * basis[j];
    }
  }
  Matrix inverse;
  if (!invert(n, inverse)) return std::numeric_limits<double>::quiet_NaN();
  double a = 0.0, b = 0.0;
  for (int j = 0; j < 3; ++j) a += inverse[0][j] * r[j], b += inverse[1][j] * r[j];
  return std::hypot(a, b);
}

double dynamic_stiffness(const std::vector<double>& force_n, const std::vector<double>& displacement_m,
                         double period_s, double frequency_hz, std::size_t first, std::size_t last) {
  return amplitude_at(force_n, period_s, frequency_hz, first, last) /
         amplitude_at(displacement_m, period_s, frequency_hz, first, last);
}

}  // namespace purkinje::app
