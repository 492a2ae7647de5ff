#include "sim_commands.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "arm_config_file.hpp"
#include "config_error.hpp"
#include "json_writer.hpp"
#include "purkinje/sim/dynamics_validation.hpp"
#include "purkinje/sim/sim_bench.hpp"

namespace purkinje::app {
namespace {

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: %s\n", message.c_str());
  return code;
}

}  // namespace

int bench_sim(const std::string& arm_file, double seconds, int runs, bool json) {
  sim::ArmConfig arm;
  try {
    arm = load_arm_config(arm_file);
  } catch (const ConfigError& e) {
    return fail(2, e.what());
  }
  const auto median_rtf = [&](CommandMode mode) {
    std::vector<double> rtf;
    for (int i = 0; i < runs; ++i) rtf.push_back(sim::measure_real_time_factor(arm, seconds, mode));
    std::sort(rtf.begin(), rtf.end());
    return rtf[rtf.size() / 2];
  };
  double torque = 0.0, position = 0.0;
  try {
    torque = median_rtf(CommandMode::kTorque);
    position = median_rtf(CommandMode::kPosition);
  } catch (const std::exception& e) {
    return fail(1, arm_file + ": " + e.what());
  }
  if (json) {
    JsonWriter j;
    j.begin_object().field("arm", arm_file).field("simulated_s", seconds).field("runs", runs);
    j.field("torque_real_time_factor", torque).field("position_real_time_factor", position).end_object();
    std::fputs(j.str().c_str(), stdout);
  } else {
    std::printf("simulated arm (%s), median of %d runs of %.3g s simulated:\n", arm_file.c_str(), runs, seconds);
    std::printf("  torque mode:   %6.1fx real time\n", torque);
    std::printf("  position mode: %6.1fx real time\n", position);
  }
  return 0;
}

int validate_dynamics(const std::vector<std::string>& files, const std::string& urdf_path, bool assist_spring,
                      bool json) {
  try {
    std::vector<sim::DynamicsRecording> recordings;
    for (const std::string& f : files) recordings.push_back(sim::read_recording_csv(f, sim::baxter_left_arm_joints()));
    sim::AssistSpring spring;
    spring.enabled = assist_spring;
    const sim::ValidationReport report = sim::validate_dynamics(recordings, urdf_path, spring);
    std::fputs((json ? sim::format_json(report) : sim::format_table(report)).c_str(), stdout);
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}

}  // namespace purkinje::app
