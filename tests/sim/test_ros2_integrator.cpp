// The ROS2 step against closed-form physics: one series elastic joint turning about the
// vertical (no gravity torque), so the arm is linear, x' = A x + B tau, and its exact
// trajectory is the matrix exponential. The link is Baxter's hand about W2 (5.7e-4 kg m^2,
// URDF damping 0.7 N m s/rad) on the wrist's SEA (k 250 N m/rad, b 1 N m s/rad, J_r 0.01 kg m^2):
// its stiff mode, about -2,900/s, is what held RK-Merson to 1 ms steps.
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr double kLinkInertia_kgm2 = 5.7e-4, kLinkDamping_nms = 0.7;
constexpr double kK = 250.0, kB = 1.0, kRotorInertia_kgm2 = 0.01;
constexpr double kMass_kg = 0.1;  // a point mass at r = sqrt(I / m) from the axis
constexpr double kTorque_nm = 0.05;

std::string exact(double v) {
  std::ostringstream out;
  out << std::setprecision(17) << v;
  return out.str();
}

std::string vertical_joint_urdf() {
  const double r = std::sqrt(kLinkInertia_kgm2 / kMass_kg);
  return R"(<?xml version="1.0"?>
<robot name="hand">
  <link name="world"/>
  <link name="hand">
    <inertial>
      <origin xyz=")" + exact(r) + R"( 0 0" rpy="0 0 0"/>
      <mass value=")" + exact(kMass_kg) + R"("/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="w2" type="revolute">
    <parent link="world"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="15" lower="-3.05" upper="3.05" velocity="4"/>
    <dynamics damping=")" + exact(kLinkDamping_nms) + R"(" friction="0"/>
  </joint>
</robot>
)";
}

ArmConfig hand_config(double period_s, double accuracy) {
  ArmConfig c = test::pendulum_config(test::write_urdf("vertical_hand.urdf", vertical_joint_urdf()));
  c.joints = {"w2"};
  c.sea = {SeaParams{kK, kRotorInertia_kgm2, kB}};
  c.control_period_s = period_s;
  c.position_loop_rate_hz = 2000.0;  // a whole multiple of every period used here
  c.integrator_max_step_s = period_s;
  c.integrator_accuracy = accuracy;
  return c;
}

using Mat5 = std::array<std::array<double, 5>, 5>;

Mat5 multiply(const Mat5& a, const Mat5& b) {
  Mat5 c{};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// exp(M), scaling and squaring: Taylor to 20 terms on M / 2^s with |M / 2^s| < 1/2.
Mat5 expm(Mat5 m) {
  double norm = 0.0;
  for (const auto& row : m) {
    double sum = 0.0;
    for (double v : row) sum += std::abs(v);
    norm = std::max(norm, sum);
  }
  const int s = std::max(0, static_cast<int>(std::ceil(std::log2(norm))) + 1);
  for (auto& row : m)
    for (double& v : row) v /= std::ldexp(1.0, s);
  Mat5 result{}, term{};
  for (int i = 0; i < 5; ++i) result[i][i] = term[i][i] = 1.0;
  for (int n = 1; n <= 20; ++n) {
    term = multiply(term, m);
    for (auto& row : term)
      for (double& v : row) v /= n;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) result[i][j] += term[i][j];
  }
  for (int i = 0; i < s; ++i) result = multiply(result, result);
  return result;
}

// The torque held over period k: a 10 Hz swing about a bias, so the rotor and the link keep
// moving against each other (the rotor mode is at sqrt(k / J_r) = 25 Hz).
double torque_nm(long k, double period_s) {
  return kTorque_nm * (1.0 + std::sin(2.0 * M_PI * 10.0 * static_cast<double>(k) * period_s));
}

// The exact lockstep trajectory: with the torque held over each period, x = (q, u, theta, w)
// steps exactly as x+ = e^{A h} x + (int_0^h e^{A s} ds) B tau. The torque rides as a fifth
// state that stays put, so one exponential holds both: [x; tau]+ = exp([A B; 0 0] h) [x; tau].
Mat5 exact_step(double h) {
  const double i = kLinkInertia_kgm2, j = kRotorInertia_kgm2;
  Mat5 a{};
  a[0][1] = 1.0;
  a[1][0] = -kK / i;
  a[1][1] = -(kB + kLinkDamping_nms) / i;
  a[1][2] = kK / i;
  a[1][3] = kB / i;
  a[2][3] = 1.0;
  a[3][0] = kK / j;
  a[3][1] = kB / j;
  a[3][2] = -kK / j;
  a[3][3] = -kB / j;
  a[3][4] = 1.0 / j;
  for (auto& row : a)
    for (double& v : row) v *= h;
  return expm(a);
}

struct Result {
  double max_error_rad = 0.0;  // link or rotor angle, at any period's end
  double realizations_per_period = 0.0;
};

Result simulate(double period_s, double accuracy, double duration_s) {
  SimbodyArm arm(hand_config(period_s, accuracy));
  arm.reset(JointVector{});
  const Mat5 step = exact_step(period_s);
  std::array<double, 5> x{};
  JointCommand cmd;
  cmd.mode = CommandMode::kTorque;
  cmd.dof = 1;
  const auto periods = static_cast<long>(std::lround(duration_s / period_s));
  Result r;
  for (long k = 0; k < periods; ++k) {
    cmd.torque_nm[0] = torque_nm(k, period_s);
    EXPECT_TRUE(arm.write(cmd));
    x[4] = cmd.torque_nm[0];
    std::array<double, 5> next{};
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 5; ++col) next[row] += step[row][col] * x[col];
    x = next;
    JointState s;
    arm.read(s);
    r.max_error_rad = std::max({r.max_error_rad, std::abs(s.position_rad[0] - x[0]),
                                std::abs(arm.rotor_position_rad()[0] - x[2])});
  }
  r.realizations_per_period = static_cast<double>(arm.realizations()) / static_cast<double>(periods);
  return r;
}

// At the default accuracy a period is one step (a few split at the start, when the torque
// first bends the spring): the stiff mode, h lambda = -5.8, costs nothing.
TEST(Ros2, StiffSeaJointFollowsTheExactLockstepTrajectoryAtOneStepAPeriod) {
  const Result r = simulate(0.002, 1e-3, 0.5);
  std::printf("max error %.3e rad, %.3f evaluations a period\n", r.max_error_rad, r.realizations_per_period);
  // A fiftieth of the whole arm's tolerance against a converged run (5e-5 rad,
  // test_integration_accuracy.cpp) on a motion of ~0.04 rad.
  EXPECT_LT(r.max_error_rad, 1e-6);
  EXPECT_LT(r.realizations_per_period, 2.1);
}

TEST(Ros2, ErrorFallsAsTheSquareOfTheStep) {
  std::array<double, 3> errors{};
  const std::array<double, 3> periods = {0.002, 0.001, 0.0005};
  for (std::size_t n = 0; n < periods.size(); ++n) {
    const Result r = simulate(periods[n], 0.5, 0.5);  // accuracy 0.5: never split, one step a period
    EXPECT_DOUBLE_EQ(r.realizations_per_period, 2.0);
    errors[n] = r.max_error_rad;
  }
  std::printf("errors %.3e %.3e %.3e rad\n", errors[0], errors[1], errors[2]);
  for (std::size_t n = 0; n + 1 < errors.size(); ++n) {
    const double order = std::log2(errors[n] / errors[n + 1]);
    EXPECT_GT(order, 1.8) << periods[n];
    EXPECT_LT(order, 2.2) << periods[n];
  }
}

}  // namespace
}  // namespace purkinje::sim
