// Physical consistency of identified parameters: the pseudo-inertia test of a rigid body and
// the constrained solve that keeps a fit physical where a free fit would not be.
#include "purkinje/sim/constrained_least_squares.hpp"

#include <gtest/gtest.h>

#include <random>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/pseudo_inertia.hpp"

namespace purkinje::sim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::vector<std::string> kLeftArm = {"left_s0", "left_s1", "left_e0", "left_e1",
                                           "left_w0", "left_w1", "left_w2"};

ScaledPseudoInertia scaled(const Inertial& in, const LinkScale& s) {
  const LinkParameters pi = link_parameters(in);
  return standard_from_scaled(s).inverse() * Eigen::Map<const Eigen::Matrix<double, 10, 1>>(pi.data());
}

TEST(PseudoInertia, UrdfLinksArePositiveDefiniteAndOfOrderOne) {
  const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm);
  for (const ChainJoint& j : chain.joints) {
    const ScaledPseudoInertia x = scaled(j.lumped, link_scale(j.lumped));
    EXPECT_EQ(inertial_inconsistency(j.lumped), "") << j.name;
    EXPECT_GT(smallest_eigenvalue(x), 0.0) << j.name;
    // Scaled by its own mass and size, a link's J~ has m~ = 1 and trace(Sigma~) = 1.
    const Eigen::Matrix4d J = pseudo_inertia_matrix(x);
    EXPECT_NEAR(J(3, 3), 1.0, 1e-12);
    EXPECT_NEAR((J.topLeftCorner<3, 3>().trace()), 1.0, 1e-12);
    // The coordinates' Euclidean norm is J~'s Frobenius norm, so projecting is eigenvalue clamping.
    EXPECT_NEAR(x.norm(), J.norm(), 1e-12);
  }
}

TEST(PseudoInertia, BreakingTheTriangleInequalityMakesItIndefinite) {
  // A thin rod along x has Ixx ~ 0 and Iyy = Izz; Ixx above Iyy + Izz is no body at all.
  Inertial rod{1.0, {0.0, 0.0, 0.1}, {1e-6, 0.01, 0.01, 0.0, 0.0, 0.0}};
  const LinkScale s = link_scale(rod);
  EXPECT_EQ(inertial_inconsistency(rod), "");
  EXPECT_GT(smallest_eigenvalue(scaled(rod, s)), 0.0);
  Inertial impossible = rod;
  impossible.inertia_com_kgm2 = {0.03, 0.01, 0.01, 0.0, 0.0, 0.0};
  EXPECT_NE(inertial_inconsistency(impossible), "");
  EXPECT_LT(smallest_eigenvalue(scaled(impossible, s)), 0.0);
  Inertial negative = rod;
  negative.mass_kg = -1.0;
  EXPECT_EQ(inertial_inconsistency(negative), "the mass must be > 0 kg");
}

ParameterConstraints one_body() {
  ParameterConstraints c;
  c.rigid_bodies = {0};
  c.min_eigenvalue = 1e-6;
  return c;
}

// J~ of a point-like mass of -0.5 kg: what a free fit returns when the data asks for it.
ScaledPseudoInertia negative_mass() {
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J.topLeftCorner<3, 3>() = Eigen::Vector3d(0.3, 0.2, 0.1).asDiagonal();
  J(0, 3) = J(3, 0) = 0.05;
  J(3, 3) = -0.5;
  return scaled_coordinates(J);
}

TEST(ConstrainedLeastSquares, WithIdentityItIsTheEigenvalueClamp) {
  // min 1/2 |x - b|^2 over the set is the projection of b: clamp J~(b)'s eigenvalues.
  const VectorXd b = negative_mass();
  const ConstrainedSolution s =
      solve_constrained_least_squares(MatrixXd::Identity(10, 10), b, one_body());
  ASSERT_TRUE(s.converged);
  EXPECT_GT(s.iterations, 0);
  const VectorXd expected = project_to_rigid_body(b, 1e-6);
  // The barrier's duality gap, 4 / t < 1e-10 (1 + |f|), bounds the distance to ~1e-5.
  EXPECT_LT((s.x - expected).norm(), 1e-4);
  EXPECT_GE(smallest_eigenvalue(s.x), 1e-6);
}

TEST(ConstrainedLeastSquares, WhereTheFreeFitGoesNegativeTheSolveStaysABodyAndOptimal) {
  // Data a free fit explains exactly with a negative mass.
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  MatrixXd A(200, 10);
  for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = normal(random);
  const VectorXd x_bad = negative_mass();
  const VectorXd y = A * x_bad;
  const MatrixXd P = A.transpose() * A;
  const VectorXd q = A.transpose() * y;
  const VectorXd free_fit = P.llt().solve(q);
  ASSERT_LT(pseudo_inertia_matrix(free_fit)(3, 3), 0.0);  // the free fit's mass is negative

  const ConstrainedSolution s = solve_constrained_least_squares(P, q, one_body());
  ASSERT_TRUE(s.converged);
  const Eigen::Matrix4d J = pseudo_inertia_matrix(s.x);
  EXPECT_GT(J(3, 3), 0.0);                    // positive mass
  EXPECT_GE(smallest_eigenvalue(s.x), 1e-6);  // and the triangle inequalities (J~ > 0)
  const auto f = [&](const VectorXd& x) { return 0.5 * x.dot(P * x) - q.dot(x); };
  // Better than clamping the free fit, and no feasible point beats it: the first-order
  // condition of a convex problem, grad f(x*) . (z - x*) >= 0, at random bodies z.
  EXPECT_LE(f(s.x), f(project_to_rigid_body(free_fit, 1e-6)));
  const VectorXd gradient = P * s.x - q;
  for (int k = 0; k < 200; ++k) {
    Eigen::Matrix4d R;
    for (Eigen::Index i = 0; i < 16; ++i) R.data()[i] = normal(random);
    const VectorXd z = scaled_coordinates(R * R.transpose() + 1e-6 * Eigen::Matrix4d::Identity());
    EXPECT_GE(gradient.dot(z - s.x), -1e-6 * (1.0 + gradient.norm() * (z - s.x).norm()));
  }
}

TEST(ConstrainedLeastSquares, ABoundCoordinateStopsAtZero) {
  // min 1/2 (x + 1)^2 over x >= 0 is x = 0, to the barrier's gap 1 / t < 1e-10 (1 + |f|).
  ParameterConstraints c;
  c.nonnegative = {0};
  const ConstrainedSolution s = solve_constrained_least_squares(MatrixXd::Identity(1, 1), -VectorXd::Ones(1), c);
  ASSERT_TRUE(s.converged);
  EXPECT_GE(s.x[0], 0.0);
  EXPECT_LT(s.x[0], 1e-9);
}

TEST(ConstrainedLeastSquares, AFeasibleFreeFitIsReturnedAsIs) {
  const VectorXd b = project_to_rigid_body(negative_mass(), 0.01);
  const ConstrainedSolution s = solve_constrained_least_squares(2.0 * MatrixXd::Identity(10, 10), 2.0 * b, one_body());
  EXPECT_EQ(s.iterations, 0);
  EXPECT_LT((s.x - b).norm(), 1e-14);
}

}  // namespace
}  // namespace purkinje::sim
