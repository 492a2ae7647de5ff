// The `factory` plugin: Baxter's factory position mode modelled as the reference through a
// first-order lag. Its one time constant (0.19 s) was identified from the paper's circle figure
// (Table III, 0.077 rad); the same constant must then predict the paper's eight (0.063) and
// target-reaching (0.026) figures, which it was not fitted on (docs/factory-baseline.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "purkinje/services/plugin_loader.hpp"
#include "trial/trajectory.hpp"

namespace purkinje {
namespace {

constexpr double kPeriodS = 0.002;
constexpr double kSmoothingS = 0.19;  // the factory plugin's default

struct Factory {
  LoadedController plugin = LoadedController::load("factory", {PURKINJE_TEST_PLUGIN_DIR});
  explicit Factory(std::size_t dof, const JointVector& start_rad) {
    ControllerConfig config;
    config.dof = dof;
    config.period_s = kPeriodS;
    plugin.configure(config);
    JointState s;
    s.dof = dof;
    s.position_rad = start_rad;
    EXPECT_TRUE(plugin.controller().activate(s, JointCommand{}));
  }
  JointVector step(const JointVector& reference_rad, std::size_t dof) {
    JointReference r;
    r.dof = dof;
    r.position_rad = reference_rad;
    JointCommand c;
    EXPECT_TRUE(plugin.controller().update({0.0, kPeriodS, nullptr, &r}, c));
    EXPECT_EQ(c.mode, CommandMode::kPosition);
    return c.position_rad;
  }
};

TEST(FactoryBaseline, StepResponseIsTheFirstOrderLag) {
  Factory factory(1, JointVector{});
  const JointVector one{1.0};
  const auto tau_ticks = static_cast<std::size_t>(std::lround(kSmoothingS / kPeriodS));  // 95
  JointVector q{};
  for (std::size_t k = 0; k < tau_ticks; ++k) q = factory.step(one, 1);
  EXPECT_NEAR(q[0], -std::expm1(-static_cast<double>(tau_ticks) * kPeriodS / kSmoothingS), 1e-12);
  EXPECT_NEAR(q[0], 1.0 - std::exp(-1.0), 1e-12);  // 0.19 s is exactly 95 periods
}

// MAE over s0..w1 of the filtered command against the reference: what an arm whose position
// loop tracks its command perfectly shows. Periodic tasks run three laps and score the last.
double filter_mae_rad(const std::string& file, bool periodic) {
  const std::vector<JointVector> q = app::load_joint_samples(file, app::kArmDof, 1000);
  Factory factory(app::kArmDof, q.front());
  const std::size_t laps = periodic ? 3 : 1;
  double sum = 0.0;
  for (std::size_t lap = 0; lap < laps; ++lap)
    for (const JointVector& r : q) {
      const JointVector c = factory.step(r, app::kArmDof);
      if (lap + 1 < laps) continue;
      for (std::size_t j = 0; j < app::kMaeJoints; ++j) sum += std::abs(c[j] - r[j]);
    }
  return sum / static_cast<double>(q.size() * app::kMaeJoints);
}

const std::string kTrajectories = std::string(PURKINJE_SOURCE_DIR) + "/config/trajectories/";

TEST(FactoryBaseline, ReproducesThePapersCircleFigureItWasIdentifiedOn) {
  // 0.19 s rounds the fitted 0.189 s: 2 % on the figure.
  EXPECT_NEAR(filter_mae_rad(kTrajectories + "horizontalCircle_1000samples_2seconds_r12_position.txt", true), 0.077,
              0.02 * 0.077);
}

TEST(FactoryBaseline, PredictsThePapersEightAndTargetFiguresWithin15Percent) {
  // Offline the prediction lands at -10 % (eight) and -7 % (target); 15 % leaves room for
  // the rounding of tau and nothing else: a model that only fitted the circle would miss.
  EXPECT_NEAR(filter_mae_rad(kTrajectories + "eightTrajectory_1000samples_2seconds_r12_position.txt", true), 0.063,
              0.15 * 0.063);
  // The eight reaching movements back to back, each from rest at the common start.
  EXPECT_NEAR(filter_mae_rad(kTrajectories + "positions_target_reaching_1_0s_0_0s.txt", false), 0.026, 0.15 * 0.026);
}

TEST(FactoryBaseline, RefusesANegativeTimeConstant) {
  LoadedController plugin = LoadedController::load("factory", {PURKINJE_TEST_PLUGIN_DIR});
  ControllerConfig config;
  config.dof = 2;
  config.params.set_numbers("command_smoothing_s", {-0.1}, "task.yaml:3:5");
  try {
    plugin.configure(config);
    FAIL() << "configure accepted a negative time constant";
  } catch (const PluginError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("command_smoothing_s"), std::string::npos) << what;
    EXPECT_NE(what.find("task.yaml:3:5"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace purkinje
