// The program's exit codes, and the one place an error's code is chosen: from its type
// (purkinje/types/error.hpp), never from where it was caught.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <string>

namespace purkinje::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;       // the run or the command failed on the way
inline constexpr int kExitUsage = 2;         // the input is wrong: a file, a value, a request
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

// kExitUsage for an error the user's input causes (ConfigError, ParameterError, PluginError,
// UrdfError, SimulationError, WeightsFileError, CheckpointError, RecordingError,
// NoSimulatorError, SwitchError); kExitFailure for the rest (DdsError, LoopError,
// ResourceError, any other exception).
int exit_code_for(const std::exception& e) noexcept;

// Prints "purkinje: <prefix><what>" on stderr as one line; returns exit_code_for(e).
int report_error(const std::exception& e, const std::string& prefix = "");

// A sub-command's exit code out of CLI11's callback: CLI::RuntimeError carries it out of
// CLI::App::parse to main, which returns it (CLI11 prints nothing for it).
inline void exit_with(int code) {
  if (code != kExitOk) throw CLI::RuntimeError(code);
}

}  // namespace purkinje::app
