#include "config/exit_code.hpp"

#include <cstdio>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

template <class... Errors>
bool is_one_of(const std::exception& e) noexcept {
  return (... || (dynamic_cast<const Errors*>(&e) != nullptr));
}

}  // namespace

int exit_code_for(const std::exception& e) noexcept {
  return is_one_of<ConfigError, ParameterError, PluginError, UrdfError, SimulationError, WeightsFileError,
                   CheckpointError, RecordingError, NoSimulatorError, SwitchError, RunFolderError>(e)
             ? kExitUsage
             : kExitFailure;
}

int report_error(const std::exception& e, const std::string& prefix) {
  std::string what = prefix + e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';  // one line, whatever a library put in its message
  std::fprintf(stderr, "purkinje: %s\n", what.c_str());
  return exit_code_for(e);
}

}  // namespace purkinje::app
