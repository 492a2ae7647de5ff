// How a sub-command's exit code leaves CLI11's callback: CLI::RuntimeError carries it out of
// CLI::App::parse to main, which returns it (CLI11 prints nothing for it).
#pragma once

#include <CLI/CLI.hpp>

namespace purkinje::app {

inline void exit_with(int code) {
  if (code != 0) throw CLI::RuntimeError(code);
}

}  // namespace purkinje::app
