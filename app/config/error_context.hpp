// A step that reads a file names it in the error it lets through, and leaves the error's type
// (hence the exit code) alone; a library's own exception becomes the step's error type.
#pragma once

#include <exception>
#include <string>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

// Runs `step`; a purkinje::Error it throws gets "file: " before its message, any other
// exception becomes AsError("file: <what>"). NoSimulatorError is about the build: it passes as is.
template <class AsError, class Step>
auto naming_file(const std::string& file, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const NoSimulatorError&) {
    throw;
  } catch (Error& e) {
    e.add_context(file);
    throw;
  } catch (const std::exception& e) {
    throw AsError(file + ": " + e.what());
  }
}

}  // namespace purkinje::app
