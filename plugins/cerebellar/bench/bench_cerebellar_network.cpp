// Full-size network and controller steps; real time is one step per 2 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

constexpr double kPi = 3.14159265358979323846;

// The circle task's trajectory shape: each joint a 2 s sine over its field range.
void BM_NetworkStep(benchmark::State& state) {
  const NetworkShape shape;
  CerebellarNetwork net(shape, NetworkParams{});
  std::vector<JointFieldRanges> ranges(shape.joints, JointFieldRanges{{{-1, 1}, {-1, 1}, {-1, 1}, {-1, 1}}});
  MossyFibreEncoder mf(shape, ranges);
  ClimbingFibreEncoder cf(shape, ClimbingFibreParams{}, 0.002, 1234);
  std::vector<std::uint32_t> mf_spikes(shape.joints * 4), cf_spikes(shape.pc_count());
  std::vector<double> error(shape.joints);
  long step = 0;
  for (auto _ : state) {
    const double t = 0.002 * static_cast<double>(step++);
    JointVector q{}, qdot{};
    for (std::size_t j = 0; j < shape.joints; ++j) {
      q[j] = std::sin(kPi * t + static_cast<double>(j));
      qdot[j] = std::cos(kPi * t + static_cast<double>(j));
      error[j] = 0.01 * std::sin(kPi * t);
    }
    mf.encode(q, q, qdot, qdot, mf_spikes);
    const std::size_t n = cf.encode(error, cf_spikes);
    net.step(mf_spikes, {cf_spikes.data(), n});
  }
  state.counters["gc_spikes_per_step"] =
      benchmark::Counter(static_cast<double>(net.total_spikes().gc) / static_cast<double>(step));
  state.counters["realtime_factor"] =
      benchmark::Counter(0.002 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NetworkStep)->Unit(benchmark::kMicrosecond)->Iterations(3000);

void BM_ControllerUpdate(benchmark::State& state) {
  ControllerConfig config;
  config.dof = 7;
  config.seed = 1234;
  for (std::size_t j = 0; j < 7; ++j) {
    config.effort_limit_nm[j] = 50.0;
    config.envelope.position_min_rad[j] = -1.0;
    config.envelope.position_max_rad[j] = 1.0;
    config.envelope.velocity_min_rad_s[j] = -1.0;
    config.envelope.velocity_max_rad_s[j] = 1.0;
  }
  CerebellarController controller;
  controller.configure(config);
  JointState js;
  js.dof = 7;
  JointReference ref;
  ref.dof = 7;
  JointCommand cmd;
  controller.activate(js, cmd);
  long step = 0;
  for (auto _ : state) {
    const double t = 0.002 * static_cast<double>(step++);
    for (std::size_t j = 0; j < 7; ++j) {
      ref.position_rad[j] = 0.8 * std::sin(kPi * t + static_cast<double>(j));
      ref.velocity_rad_s[j] = 0.8 * kPi * std::cos(kPi * t + static_cast<double>(j));
      js.position_rad[j] = 0.9 * ref.position_rad[j];
      js.velocity_rad_s[j] = 0.9 * ref.velocity_rad_s[j];
    }
    UpdateInput in{t, 0.002, &js, &ref};
    benchmark::DoNotOptimize(controller.update(in, cmd));
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(0.002 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ControllerUpdate)->Unit(benchmark::kMicrosecond)->Iterations(3000);

}  // namespace

BENCHMARK_MAIN();
