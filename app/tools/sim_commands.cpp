#include "tools/sim_commands.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "config/arm_config_file.hpp"
#include "config/exit_code.hpp"
#include "purkinje/sim/dynamics_validation.hpp"
#include "purkinje/sim/sim_bench.hpp"
#include "purkinje/types/error.hpp"
#include "run/json_writer.hpp"

namespace purkinje::app {

int bench_sim(const std::string& arm_file, double seconds, int runs, bool json) {
  sim::ArmConfig arm;
  try {
    arm = load_arm_config(arm_file);
  } catch (const ConfigError& e) {
    return report_error(e);
  }
  // The realization count is deterministic: any run's will do.
  const auto median_speed = [&](CommandMode mode) {
    std::vector<sim::SimSpeed> speeds;
    for (int i = 0; i < runs; ++i) speeds.push_back(sim::measure_sim_speed(arm, seconds, mode));
    std::sort(speeds.begin(), speeds.end(),
              [](const auto& a, const auto& b) { return a.real_time_factor < b.real_time_factor; });
    return speeds[speeds.size() / 2];
  };
  sim::SimSpeed torque, position;
  try {
    torque = median_speed(CommandMode::kTorque);
    position = median_speed(CommandMode::kPosition);
  } catch (const std::exception& e) {
    return report_error(e, arm_file + ": ");
  }
  if (json) {
    JsonWriter j;
    j.begin_object().field("arm", arm_file).field("simulated_s", seconds).field("runs", runs);
    j.field("torque_real_time_factor", torque.real_time_factor)
        .field("position_real_time_factor", position.real_time_factor)
        .field("torque_realizations_per_period", torque.realizations_per_period)
        .field("position_realizations_per_period", position.realizations_per_period)
        .end_object();
    std::fputs(j.str().c_str(), stdout);
  } else {
    std::printf("simulated arm (%s), median of %d runs of %.3g s simulated:\n", arm_file.c_str(), runs, seconds);
    std::printf("  torque mode:   %6.1fx real time, %5.2f realizations per period\n", torque.real_time_factor,
                torque.realizations_per_period);
    std::printf("  position mode: %6.1fx real time, %5.2f realizations per period\n", position.real_time_factor,
                position.realizations_per_period);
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
    return report_error(e);
  }
  return 0;
}

}  // namespace purkinje::app
