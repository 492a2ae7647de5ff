// Shared by the DDS program tests: the shipped robot.yaml on a test's own domain, sim-robot
// as a child process, the run's arguments, a number read from summary.json.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {

namespace fs = std::filesystem;

inline const std::string kSource = PURKINJE_SOURCE_DIR;
inline const std::string kProgram = PURKINJE_PROGRAM;
inline constexpr double kPeriodS = 0.002;  // the circle task's sample period

// The shipped robot.yaml with its own domain. Stale after 250 ticks (0.5 s): a loaded CI
// machine may stall a process for tens of ms, which must not end a run that should finish.
inline std::string dds_config(const TempDir& dir, int domain_id, double wait_for_state_s = 10.0) {
  std::string text = read_text(kSource + "/config/dds/robot.yaml");
  auto set = [&text](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  set("# domain_id: 0", "domain_id: " + std::to_string(domain_id));
  set("# stale_after_ticks: 3", "stale_after_ticks: 250");
  set("wait_for_state_s: 10.0", "wait_for_state_s: " + std::to_string(wait_for_state_s));
  return dir.write("robot.yaml", text);
}

inline ChildProcess start_robot(const std::string& config, const TempDir& dir) {
  // --seconds bounds its life should the destructor's signals never arrive.
  return ChildProcess(kProgram, {"sim-robot", "--config", config, "--seconds", "300", "--realtime"}, kSource,
                      (dir.path() / "robot.log").string());
}

inline std::string run_args(const std::string& config, const fs::path& out, int trials, const std::string& telemetry) {
  return "run config/tasks/circle.yaml --controller position --trials " + std::to_string(trials) +
         " --hal dds --dds-config '" + config + "' --realtime --telemetry " + telemetry + " --out '" + out.string() +
         "'";
}

// The value of `"key": <number>` in summary.json, the first after `section`'s key.
inline double json_number(const std::string& json, const std::string& key, const std::string& section = "") {
  const std::size_t from = section.empty() ? 0 : json.find("\"" + section + "\": ");
  if (from == std::string::npos) return std::nan("");
  const std::size_t at = json.find("\"" + key + "\": ", from);
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(at + key.size() + 4));
}

}  // namespace purkinje::app::testing
