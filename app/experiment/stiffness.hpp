// The stiffness an arm shows under a controller, from force probes at its end effector: the
// Cartesian stiffness matrix from steady deflections under force steps (K D = F, D and F the
// probes' deflections and forces as columns), its eigenvalues and least-stiff direction, the
// joint-space stiffness per joint, and the dynamic stiffness |F| / |x| at a sinusoid's
// frequency. Any number of axes (the experiment probes x, y, z; a planar arm two). Off-RT.
#pragma once

#include <cstddef>
#include <vector>

namespace purkinje::app {

using Matrix = std::vector<std::vector<double>>;  // row-major, square

struct StiffnessEstimate {
  bool valid = false;           // false: the deflections do not span the axes (no matrix)
  Matrix matrix;                // the symmetric part of F D^-1 (N/m)
  double asymmetry = 0.0;       // |K - K^T| / |K| (Frobenius) of F D^-1 before symmetrising
  std::vector<double> eigenvalues;            // of `matrix`, ascending (N/m)
  std::vector<double> least_stiff_direction;  // unit eigenvector of eigenvalues[0]
};

// forces_n[p] and deflections_m[p]: probe p's force and the steady deflection it caused, one
// probe per axis at least (more: least squares, K = F D^T (D D^T)^-1).
StiffnessEstimate cartesian_stiffness(const Matrix& forces_n, const Matrix& deflections_m);

// Per joint j, the stiffness k_j (N m/rad) that best explains tau_j = k_j dq_j over the probes
// (least squares through zero): a joint controller's stiffness, with the probes' joint torques
// tau = J^T F and joint deflections. NaN for a joint no probe moved.
std::vector<double> joint_stiffness(const Matrix& torques_nm, const Matrix& deflections_rad);

// Eigenvalues (ascending) and unit eigenvectors (as rows, in the same order) of a symmetric matrix
// (cyclic Jacobi rotations).
struct SymmetricEigen {
  std::vector<double> values;
  Matrix vectors;
};
SymmetricEigen symmetric_eigen(Matrix a);

// Mean of (x[k] - baseline[k]) over samples [first, last): a steady deflection against the same
// trial without the force.
double mean_deflection(const std::vector<double>& x, const std::vector<double>& baseline, std::size_t first,
                       std::size_t last);

// The amplitude (|a sin + b cos|) of the component of v at frequency_hz over samples [first, last)
// at period_s, by least squares on sin, cos and a constant; give it whole periods.
double amplitude_at(const std::vector<double>& v, double period_s, double frequency_hz, std::size_t first,
                    std::size_t last);

// Dynamic stiffness |F(f)| / |x(f)| (N/m): force and displacement along the force's axis
// (displacement against the same trial without the force), at the force's frequency.
double dynamic_stiffness(const std::vector<double>& force_n, const std::vector<double>& displacement_m,
                         double period_s, double frequency_hz, std::size_t first, std::size_t last);

}  // namespace purkinje::app
