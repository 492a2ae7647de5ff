#include "commands.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "arm_config_file.hpp"
#include "config_error.hpp"
#include "json_writer.hpp"
#include "purkinje/plugin_loader.hpp"
#include "purkinje/sim/dynamics_validation.hpp"
#include "purkinje/sim/sim_bench.hpp"
#include "trajectory.hpp"

#ifndef PURKINJE_CONFIG_DIR
#define PURKINJE_CONFIG_DIR "config"
#endif

namespace purkinje::app {

namespace {

// ./config when run from the source tree, else the source tree the program was built from.
std::string config_file(const std::string& relative) {
  const std::filesystem::path local = std::filesystem::path("config") / relative;
  if (std::filesystem::exists(local)) return local.string();
  return (std::filesystem::path(PURKINJE_CONFIG_DIR) / relative).string();
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: %s\n", message.c_str());
  return code;
}

}  // namespace

std::string default_arm_file() { return config_file("arm/baxter_left.yaml"); }
std::string default_urdf_file() { return config_file("baxter/baxter.urdf"); }
std::string default_dds_file() { return config_file("dds/robot.yaml"); }

int list_plugins() {
  const std::vector<std::string> path = default_plugin_search_path();
  const std::vector<PluginInfo> plugins = discover_plugins(path);
  std::printf("search path:");
  for (const std::string& dir : path) std::printf(" %s", dir.c_str());
  std::printf("\n");
  if (plugins.empty()) std::printf("no controller plugins found\n");
  for (const PluginInfo& p : plugins) {
    if (p.error.empty())
      std::printf("%-12s abi %u  %s\n", p.name.c_str(), p.abi_version, p.path.c_str());
    else
      std::printf("%-12s FAILED  %s: %s\n", p.name.c_str(), p.path.c_str(), p.error.c_str());
  }
  return 0;
}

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
