// ROS2 (Verwer, Spee, Blom, Hundsdorfer 1999), a two-stage Rosenbrock-W method, with
// gamma = 1 - 1/sqrt(2): second order for any approximation J of the Jacobian, L-stable
// with the exact one. Here J holds the arm's stiff linear part (sea_w_matrix.hpp), so the
// hand on its SEA damper (about -2,900/s, h lambda = -5.8 at 2 ms) is damped, not resolved:
//   W = I - gamma h J
//   W k1 = f(t, y)
//   W k2 = f(t + h, y + h k1) - 2 k1
//   y1 = y + h (3/2 k1 + 1/2 k2),  error estimate y1 - (y + h k1) = h/2 (k1 + k2)
// Two evaluations a step, and a step is a whole hold (2 ms in torque mode, the PID's 1 ms in
// position mode) unless the estimate exceeds the accuracy. Of gamma's two L-stable roots,
// 1 - 1/sqrt(2) has the smaller error constant: on the arm, one step a hold, it came 9x
// (torque mode) and 34x (position mode) closer to the converged run of
// tests/sim/test_integration_accuracy.cpp than 1 + 1/sqrt(2) (2.7e-5 against 2.3e-4 rad).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "arm_integrator.hpp"

namespace purkinje::sim::detail {

namespace {

constexpr double kGamma = 1.0 - 0.70710678118654752440;
// M in W is refreshed when a coordinate has moved this far since the last refresh: it only
// has to keep the stiff modes in W (a W-method keeps its order for any J), and M's entries go
// as sines and cosines of the angles, a few percent per 0.05 rad. Measured on the bench's
// motion against the converged run: 1.7e-5 rad with this rule, 2.7e-5 refreshing every hold.
constexpr double kMassRefreshMoved_rad = 0.05;
// A step is never shorter than this fraction of the step cap; there it is accepted whatever
// its estimate, which bounds a write's cost (at most 1000 steps a hold).
constexpr double kMinStepFraction = 1e-3;

class Ros2Integrator final : public ArmIntegrator {
 public:
  Ros2Integrator(const SimTK::MultibodySystem& system, const ArmConfig& config, const StiffLayout& layout)
      : system_(system),
        matter_(system.getMatterSubsystem()),
        layout_(layout),
        accuracy_(config.integrator_accuracy),
        max_step_s_(config.integrator_max_step_s) {}

  void initialize(const SimTK::State& s) override {
    state_ = s;
    stage_ = s;
    const auto ny = static_cast<std::size_t>(s.getNY());
    for (std::vector<double>* v : {&y0_, &f0_, &f1_, &k1_, &k2_, &rhs_, &y1_}) v->assign(ny, 0.0);
    const int nu = s.getNU();
    nq_ = static_cast<std::size_t>(s.getNQ());
    nu_ = static_cast<std::size_t>(nu);
    mass_.resize(nu, nu);
    mass_row_major_.assign(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nu), 0.0);
    q_at_mass_.assign(static_cast<std::size_t>(s.getNQ()), 0.0);
    w_.set_joints(layout_.joints, layout_.n_joints, static_cast<std::size_t>(nu), s.getUStart());
    mass_valid_ = false;
    realizations_ = 0;
    next_h_s_ = max_step_s_;
    system_.realize(state_, SimTK::Stage::Velocity);
  }

  void step_to(double boundary_s) override {
    // The inputs changed: what was realized from Dynamics on used the old ones.
    state_.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    f0_valid_ = false;
    refresh_mass_matrix_if_moved();
    const double min_step_s = kMinStepFraction * max_step_s_;
    double h = next_h_s_;
    while (state_.getTime() < boundary_s) {
      const double remaining = boundary_s - state_.getTime();
      double step = std::min(h, max_step_s_);
      // A step within a hair of the boundary ends on it: no sliver step after.
      const bool last = step >= remaining * (1.0 - 1e-9);
      if (last) step = remaining;
      const double error = attempt(step);
      // The estimate is the embedded first-order solution's, ~ h^2: scale h by its root.
      const double factor = error > 0.0 ? 0.9 / std::sqrt(error) : 5.0;
      if (error <= 1.0 || step <= min_step_s) {
        accept(last ? boundary_s : state_.getTime() + step);
        const double next = step * std::clamp(factor, 0.2, 5.0);
        h = last ? std::max(h, next) : next;  // a step cut short by the boundary says nothing
      } else {
        h = std::max(min_step_s, step * std::clamp(factor, 0.2, 0.9));
      }
    }
    next_h_s_ = std::min(h, max_step_s_);
    system_.realize(state_, SimTK::Stage::Velocity);
  }

  const SimTK::State& state() const override { return state_; }
  std::uint64_t realizations() const override { return realizations_; }

 private:
  void refresh_mass_matrix_if_moved() {
    const double* q = state_.getQ().getContiguousScalarData();
    double moved = 0.0;
    for (std::size_t i = 0; i < q_at_mass_.size(); ++i) moved = std::max(moved, std::abs(q[i] - q_at_mass_[i]));
    if (mass_valid_ && moved <= kMassRefreshMoved_rad) return;
    system_.realize(state_, SimTK::Stage::Position);
    matter_.calcM(state_, mass_);
    const int nu = mass_.nrow();
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nu; ++j) mass_row_major_[static_cast<std::size_t>(i * nu + j)] = mass_(i, j);
    }
    std::copy(q, q + q_at_mass_.size(), q_at_mass_.begin());
    mass_valid_ = true;
    factored_c_ = -1.0;
  }

  void derivative(SimTK::State& s, std::vector<double>& f) {
    system_.realize(s, SimTK::Stage::Acceleration);
    ++realizations_;
    const double* ydot = s.getYDot().getContiguousScalarData();
    std::copy(ydot, ydot + f.size(), f.begin());
  }

  // One step of h from state_ into y1_; returns the error estimate over the accuracy.
  double attempt(double h) {
    const std::size_t ny = y0_.size();
    const double* y = state_.getY().getContiguousScalarData();
    std::copy(y, y + ny, y0_.begin());
    const double c = kGamma * h;
    if (c != factored_c_) {
      w_.factor(mass_row_major_.data(), c);
      factored_c_ = c;
    }
    if (!f0_valid_) {  // a rejected step keeps its start's derivative
      derivative(state_, f0_);
      f0_valid_ = true;
    }
    w_.solve(f0_.data(), k1_.data(), ny);
    // The step's end at its left limit, one ulp before: a perturbation window that opens or
    // closes on a hold's boundary acts in the hold it belongs to (holds are [t0, t1)).
    stage_.updTime() = std::nextafter(state_.getTime() + h, state_.getTime());
    double* ys = stage_.updY().updContiguousScalarData();
    for (std::size_t i = 0; i < ny; ++i) ys[i] = y0_[i] + h * k1_[i];
    derivative(stage_, f1_);
    for (std::size_t i = 0; i < ny; ++i) rhs_[i] = f1_[i] - 2.0 * k1_[i];
    w_.solve(rhs_.data(), k2_.data(), ny);
    // Simbody's norm: the RMS of the scaled errors over q, over u and over z, the largest of
    // the three.
    std::array<double, 3> sum{};
    for (std::size_t i = 0; i < ny; ++i) {
      y1_[i] = y0_[i] + h * (1.5 * k1_[i] + 0.5 * k2_[i]);
      const double e = 0.5 * h * (k1_[i] + k2_[i]) / std::max(1.0, std::abs(y0_[i]));
      sum[i < nq_ ? 0 : i < nq_ + nu_ ? 1 : 2] += e * e;
    }
    const double worst = std::sqrt(std::max({sum[0] / std::max<std::size_t>(nq_, 1), sum[1] / std::max<std::size_t>(nu_, 1),
                                             sum[2] / std::max<std::size_t>(ny - nq_ - nu_, 1)}));
    return worst / accuracy_;
  }

  void accept(double t1) {
    state_.updTime() = t1;
    double* y = state_.updY().updContiguousScalarData();
    std::copy(y1_.begin(), y1_.end(), y);
    f0_valid_ = false;
    if (layout_.quaternion_q < 0) return;
    const int q0 = layout_.quaternion_q;
    double norm = 0.0;
    for (int i = 0; i < 4; ++i) norm += y[q0 + i] * y[q0 + i];
    norm = std::sqrt(norm);
    for (int i = 0; i < 4; ++i) y[q0 + i] /= norm;
  }

  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  StiffLayout layout_;
  double accuracy_;
  double max_step_s_;
  SimTK::State state_;  // the arm, realized to Velocity between steps
  SimTK::State stage_;  // where the second stage is evaluated
  SimTK::Matrix mass_;
  std::vector<double> mass_row_major_, q_at_mass_;
  bool mass_valid_ = false;
  SeaWMatrix w_;
  double factored_c_ = -1.0;
  std::vector<double> y0_, f0_, f1_, k1_, k2_, rhs_, y1_;
  bool f0_valid_ = false;
  std::uint64_t realizations_ = 0;
  double next_h_s_ = 0.0;
  std::size_t nq_ = 0, nu_ = 0;
};

}  // namespace

std::unique_ptr<ArmIntegrator> make_ros2_integrator(const SimTK::MultibodySystem& system, const ArmConfig& config,
                                                    const StiffLayout& layout) {
  return std::make_unique<Ros2Integrator>(system, config, layout);
}

}  // namespace purkinje::sim::detail
