// The normal equations of identification, gathered once from the recordings so every later
// solve (weights, Coulomb widths, prior spreads, cross-validation folds) only adds matrices.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/dynamics_regressor.hpp"
#include "purkinje/sim/dynamics_validation.hpp"

namespace purkinje::sim {

inline constexpr std::size_t kFrictionTerms = 3;  // per joint: viscous, offset, Coulomb

// The coordinates x: ten scaled pseudo-inertia entries per link, then per joint its viscous,
// offset and Coulomb terms (at one width of the smooth sign).
struct Layout {
  std::size_t dof = 0;
  std::size_t widths = 1;  // Coulomb widths gathered side by side
  std::size_t inertial() const { return kParametersPerLink * dof; }
  std::size_t size() const { return inertial() + kFrictionTerms * dof; }
  std::size_t friction(std::size_t joint, std::size_t term) const { return inertial() + kFrictionTerms * joint + term; }
  // Joint j's rows touch links j.. only: those, then viscous, offset and a Coulomb per width.
  std::size_t compact_size(std::size_t joint) const { return kParametersPerLink * (dof - joint) + 2 + widths; }
};

// A^T A, A^T y, y^T y over one joint's rows of one segment, in its compact columns.
struct JointGram {
  Eigen::MatrixXd G;
  Eigen::VectorXd b;
  double yy = 0.0;
  std::size_t rows = 0;
};
using SegmentGram = std::vector<JointGram>;  // one per joint

// Sum over rows of w_j (A x - y)^2 = x^T H x - 2 g^T x + c.
struct WeightedSystem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  double c = 0.0;
  double residual_sq(const Eigen::VectorXd& x) const { return x.dot(H * x) - 2.0 * g.dot(x) + c; }
  WeightedSystem& operator+=(const WeightedSystem& o);
  WeightedSystem& operator-=(const WeightedSystem& o);
};

// Rows y = recorded torque + the spring's torque (what Y pi + friction must explain), from
// the samples of each recording cut into `segments_per_file` contiguous pieces.
std::vector<SegmentGram> accumulate_normal_equations(const Layout& layout, const Chain& chain,
                                                     const std::vector<Eigen::Matrix<double, 10, 10>>& to_standard,
                                                     const ArmModel& spring_model,
                                                     const std::vector<MotionSamples>& samples,
                                                     std::size_t segments_per_file,
                                                     const std::vector<double>& widths_rad_s);

// The segments' equations at one Coulomb width, joint j's rows weighted by weights[j].
WeightedSystem weighted_system(const Layout& layout, const std::vector<const SegmentGram*>& segments,
                               const std::vector<double>& weights, std::size_t width);

// Joint j's unweighted sum of squared residuals in one segment, for coordinates x at `width`.
double joint_residual_sq(const Layout& layout, const JointGram& gram, std::size_t joint, std::size_t width,
                         const Eigen::VectorXd& x);

}  // namespace purkinje::sim
