// `purkinje identify-dynamics`: an arm's inertial parameters and joint friction identified
// from recordings of its motion and torques, scored on files held out of the fit, written as
// the parameter file an arm's `dynamics:` key names.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace purkinje::app {

struct IdentifyDynamicsOptions {
  std::vector<std::string> files;       // recordings; --holdout takes its test files from these
  std::vector<std::string> test_files;  // --test: scored only, never fitted
  std::optional<std::size_t> holdout;   // default: a quarter of the files (one at least, of two or more)
  std::string arm_file;
  std::string out_file;                 // empty: the report only
  bool json = false;
};

// Exit 0 done, 2 bad input (arm file, recordings that do not suit it, options), 1 otherwise.
int identify_dynamics(const IdentifyDynamicsOptions& options);

}  // namespace purkinje::app
