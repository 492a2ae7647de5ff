#include "identify_dynamics_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "arm_config_file.hpp"
#include "config_error.hpp"
#include "purkinje/sim/dynamics_identification.hpp"
#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::app {
namespace {

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: identify-dynamics: %s\n", message.c_str());
  return code;
}

// Which files are fitted and which scored: --test as given, else --holdout's even spread.
void split_files(const IdentifyDynamicsOptions& o, std::vector<std::string>& fit, std::vector<std::string>& test) {
  if (o.holdout && !o.test_files.empty()) throw ConfigError("--holdout and --test: expected one of them, not both");
  if (!o.test_files.empty()) {
    fit = o.files;
    test = o.test_files;
    return;
  }
  const std::size_t n = o.files.size();
  const std::size_t holdout = o.holdout ? *o.holdout : (n >= 2 ? std::max<std::size_t>(1, n / 4) : 0);
  if (holdout >= n)
    throw ConfigError("--holdout " + std::to_string(holdout) + ": expected fewer than the " + std::to_string(n) +
                      " files given (at least one must be fitted)");
  const std::vector<std::size_t> held = sim::holdout_indices(n, holdout);
  for (std::size_t i = 0; i < n; ++i)
    (std::find(held.begin(), held.end(), i) != held.end() ? test : fit).push_back(o.files[i]);
}

// Written beside the target and renamed over it: a crash leaves the old file or the new one.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(temp + ": cannot write");
  }
  std::filesystem::rename(temp, path);
}

}  // namespace

int identify_dynamics(const IdentifyDynamicsOptions& o) {
  std::vector<std::string> fit_files, test_files;
  sim::ArmConfig arm;
  try {
    split_files(o, fit_files, test_files);
    arm = load_arm_config(o.arm_file);
  } catch (const ConfigError& e) {
    return fail(2, e.what());
  }
  sim::IdentificationReport report;
  try {
    std::vector<sim::DynamicsRecording> fit, test;
    for (const auto& f : fit_files) fit.push_back(sim::read_arm_recording_csv(f, arm.joints));
    for (const auto& f : test_files) test.push_back(sim::read_arm_recording_csv(f, arm.joints));
    // Seconds of work: say so on a terminal, keep logs and error captures to the one line.
    if (::isatty(STDERR_FILENO))
      std::fprintf(stderr, "identify-dynamics: fitting %zu file(s), scoring %zu held out...\n", fit.size(), test.size());
    report = sim::identify_dynamics(fit, test, arm);
  } catch (const sim::RecordingError& e) {
    return fail(2, e.what());
  } catch (const sim::UrdfError& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  try {
    if (!o.out_file.empty()) write_atomically(o.out_file, sim::format_identified_dynamics_yaml(report, o.arm_file));
  } catch (const std::exception& e) {
    return fail(1, o.out_file + ": " + e.what());
  }
  std::fputs((o.json ? sim::format_identification_json(report) : sim::format_identification_table(report)).c_str(),
             stdout);
  if (!o.out_file.empty() && !o.json) std::printf("\nwrote %s\n", o.out_file.c_str());
  return 0;
}

}  // namespace purkinje::app
