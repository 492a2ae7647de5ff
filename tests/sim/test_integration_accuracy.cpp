// The arm's integration against a converged run: Baxter under `bench sim`'s commands for 2 s
// (torque mode: open loop, the joints swing through 0.3-2.9 rad; position mode: the 1 kHz PID
// tracking 0.1 rad at 0.5 Hz), the link angles compared at every control period.
//
// Reference: RK-Merson at accuracy 1e-7 with steps of at most 0.5 ms (30 / 45 evaluations a
// period). Tightened to 1e-10 and 0.1 ms it moves by under 1.3e-10 rad, six orders below the
// tolerance, so it stands for the exact trajectory here.
//
// Tolerance: every link angle within 5e-5 rad of the reference at every period, and 1e-5 rad
// RMS. The results tables give MAE in rad to the 4th decimal; an MAE moves by at most the
// largest joint error, so within 5e-5 rad a table moves by at most half its last digit.
// Measured (release, x86-64), max / RMS: ros2 (the default) 1.7e-5 / 4.2e-6 rad torque mode,
// 3.3e-7 / 4.8e-8 rad position mode; RK-Merson capped at 1 ms (the scheme before) 1.6e-8 / 3.3e-9 and
// 2.4e-7 / 3.2e-8 rad; SemiExplicitEuler2 at 1e-4, too coarse, 3.1e-3 / 7.0e-4 and 8.2e-5 /
// 1.6e-5 rad.
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "purkinje/sim/sim_bench.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "test_urdf.hpp"

namespace purkinje::sim {
namespace {

constexpr double kHorizon_s = 2.0;
constexpr double kMaxError_rad = 5e-5;
constexpr double kRmsError_rad = 1e-5;

ArmConfig scheme(const char* integrator, double accuracy, double max_step_s) {
  ArmConfig c = test::baxter_config();
  c.integrator = integrator;
  c.integrator_accuracy = accuracy;
  c.integrator_max_step_s = max_step_s;
  return c;
}

struct Run {
  std::vector<JointVector> q_rad;  // link angles at the end of each period
  double realizations_per_period = 0.0;
};

Run drive(const ArmConfig& config, CommandMode mode) {
  SimbodyArm arm(config);
  JointState s;
  arm.read(s);
  const JointVector q0 = s.position_rad;
  const JointVector hold = arm.model().holding_torque_nm(q0);
  const auto periods = static_cast<long>(std::lround(kHorizon_s / config.control_period_s));
  Run run;
  for (long k = 0; k < periods; ++k) {
    EXPECT_TRUE(arm.write(bench_command(mode, arm.dof(), q0, hold, k, config.control_period_s)));
    arm.read(s);
    run.q_rad.push_back(s.position_rad);
  }
  run.realizations_per_period = static_cast<double>(arm.realizations()) / static_cast<double>(periods);
  return run;
}

struct Deviation {
  double max_rad = 0.0;
  double rms_rad = 0.0;
};

Deviation deviation(const Run& reference, const Run& run) {
  Deviation d;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < reference.q_rad.size(); ++k) {
    for (std::size_t j = 0; j < 7; ++j) {
      const double e = run.q_rad[k][j] - reference.q_rad[k][j];
      d.max_rad = std::max(d.max_rad, std::abs(e));
      sum += e * e;
      ++n;
    }
  }
  d.rms_rad = std::sqrt(sum / static_cast<double>(n));
  return d;
}

const char* name(CommandMode mode) { return mode == CommandMode::kTorque ? "torque" : "position"; }

Deviation report(const char* label, const Run& reference, const ArmConfig& config, CommandMode mode) {
  const Run run = drive(config, mode);
  const Deviation d = deviation(reference, run);
  std::printf("%-30s %-8s max %.2e rad, rms %.2e rad, %.2f evaluations a period\n", label, name(mode), d.max_rad,
              d.rms_rad, run.realizations_per_period);
  return d;
}

// The default scheme and the one before it within the tolerance; a too-coarse one outside it,
// so the tolerance tells them apart. The reference run is the cost (30 / 45 k evaluations).
void check_mode(CommandMode mode) {
  const Run reference = drive(scheme("rk_merson", 1e-7, 5e-4), mode);
  const ArmConfig ros2 = test::baxter_config();
  ASSERT_EQ(ros2.integrator, "ros2");
  for (const auto& [label, config] : {std::pair<const char*, ArmConfig>{"ros2 (default)", ros2},
                                      {"rk_merson 1e-4, steps <= 1 ms", scheme("rk_merson", 1e-4, 1e-3)}}) {
    const Deviation d = report(label, reference, config, mode);
    EXPECT_LE(d.max_rad, kMaxError_rad) << label;
    EXPECT_LE(d.rms_rad, kRmsError_rad) << label;
  }
  const Deviation coarse = report("semi_explicit_euler2 1e-4", reference, scheme("semi_explicit_euler2", 1e-4, 1e-3), mode);
  EXPECT_GT(coarse.max_rad, kMaxError_rad);
  EXPECT_GT(coarse.rms_rad, kRmsError_rad);
}

TEST(IntegrationAccuracy, TorqueModeAgainstAConvergedRun) { check_mode(CommandMode::kTorque); }

TEST(IntegrationAccuracy, PositionModeAgainstAConvergedRun) { check_mode(CommandMode::kPosition); }

}  // namespace
}  // namespace purkinje::sim
