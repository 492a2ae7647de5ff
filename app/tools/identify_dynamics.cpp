#include "tools/identify_dynamics.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

#include "config/arm_config_file.hpp"
#include "config/exit_code.hpp"
#include "purkinje/sim/dynamics_identification.hpp"
#include "purkinje/types/error.hpp"
#include "run/checkpoint.hpp"

namespace purkinje::app {
namespace {

struct FileSplit {
  std::vector<std::string> fit, test;
};

// Which files are fitted and which scored: --test as given, else --holdout's even spread.
FileSplit split_files(const IdentifyDynamicsOptions& o) {
  if (o.holdout && !o.test_files.empty()) throw ConfigError("--holdout and --test: expected one of them, not both");
  if (!o.test_files.empty()) return {o.files, o.test_files};
  const std::size_t n = o.files.size();
  const std::size_t holdout = o.holdout ? *o.holdout : (n >= 2 ? std::max<std::size_t>(1, n / 4) : 0);
  if (holdout >= n)
    throw ConfigError("--holdout " + std::to_string(holdout) + ": expected fewer than the " + std::to_string(n) +
                      " files given (at least one must be fitted)");
  const std::vector<std::size_t> held = sim::holdout_indices(n, holdout);
  FileSplit split;
  for (std::size_t i = 0; i < n; ++i)
    (std::find(held.begin(), held.end(), i) != held.end() ? split.test : split.fit).push_back(o.files[i]);
  return split;
}

std::vector<sim::DynamicsRecording> read_recordings(const std::vector<std::string>& files,
                                                    const std::vector<std::string>& joints) {
  std::vector<sim::DynamicsRecording> recordings;
  for (const std::string& f : files) recordings.push_back(sim::read_arm_recording_csv(f, joints));
  return recordings;
}

}  // namespace

int identify_dynamics(const IdentifyDynamicsOptions& o) {
  try {
    const FileSplit split = split_files(o);
    const sim::ArmConfig arm = load_arm_config(o.arm_file);
    const std::vector<sim::DynamicsRecording> fit = read_recordings(split.fit, arm.joints);
    const std::vector<sim::DynamicsRecording> test = read_recordings(split.test, arm.joints);
    // Seconds of work: say so on a terminal, keep logs and error captures to the one line.
    if (::isatty(STDERR_FILENO))
      std::fprintf(stderr, "identify-dynamics: fitting %zu file(s), scoring %zu held out...\n", fit.size(), test.size());
    const sim::IdentificationReport report = sim::identify_dynamics(fit, test, arm);
    if (!o.out_file.empty()) write_file_atomically(o.out_file, sim::format_identified_dynamics_yaml(report, o.arm_file));
    std::fputs((o.json ? sim::format_identification_json(report) : sim::format_identification_table(report)).c_str(),
               stdout);
    if (!o.out_file.empty() && !o.json) std::printf("\nwrote %s\n", o.out_file.c_str());
  } catch (const std::exception& e) {
    return report_error(e, "identify-dynamics: ");
  }
  return 0;
}

}  // namespace purkinje::app
