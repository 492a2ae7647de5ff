// The product's errors, after libfranka's exception.h: one base, one subtype per cause. Callers
// catch by cause, and the program chooses its exit code from the type in one place
// (app/config/exit_code.cpp). Every message is one line naming the file, line or field and the
// form expected. Thrown off-RT only: never from a tick, a controller's update or a HAL read/write.
// Code outside the repository (a plugin, a HAL backend) throws these or derives from Error.
#pragma once

#include <stdexcept>
#include <string>

namespace purkinje {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what), what_(what) {}
  const char* what() const noexcept override { return what_.c_str(); }
  // Puts "where: " before the message (the file or step it happened in); the type stays, so a
  // step can name itself and rethrow (`throw;`) without deciding what the error means.
  void add_context(const std::string& where) { what_ = where + ": " + what_; }

 private:
  std::string what_;
};

// Thrown when a configuration file or a command-line value is malformed, out of range or inconsistent.
class ConfigError : public Error {
 public:
  using Error::Error;
};

// Thrown when a controller's parameter is missing, of another kind, out of range or not usable here.
class ParameterError : public Error {
 public:
  using Error::Error;
};

// Thrown when a controller plugin cannot be found, loaded, created or configured, or has another ABI.
class PluginError : public Error {
 public:
  using Error::Error;
};

// Thrown when a URDF cannot be read or lacks the chain, joints, inertias or limits asked for.
class UrdfError : public Error {
 public:
  using Error::Error;
};

// Thrown when the simulated arm is given a configuration, perturbation, pose or mode it cannot simulate.
class SimulationError : public Error {
 public:
  using Error::Error;
};

// Thrown when a controller's learned state (a weights file) is unreadable, torn, corrupt or of another shape.
class WeightsFileError : public Error {
 public:
  using Error::Error;
};

// Thrown when a run's record, checkpoint or kept trials are missing, torn, of another version or task.
class CheckpointError : public Error {
 public:
  using Error::Error;
};

// Thrown when a recording of the real arm is malformed, or recordings disagree in joints or rate.
class RecordingError : public Error {
 public:
  using Error::Error;
};

// Thrown when a command needs the simulator and the build has none (PURKINJE_BUILD_SIM=OFF).
class NoSimulatorError : public Error {
 public:
  using Error::Error;
};

// Thrown when a run's --out folder is held by a live run, holds an earlier run's outputs, or
// can be written by other users.
class RunFolderError : public Error {
 public:
  using Error::Error;
};

// Thrown when a switch, fallback or load names a controller the registry lacks or holds already,
// or one that refuses to take over.
class SwitchError : public Error {
 public:
  using Error::Error;
};

// Thrown when Cyclone DDS refuses an entity, or no peer answers on the wire.
class DdsError : public Error {
 public:
  using Error::Error;
};

// Thrown when the control loop refuses a controller or stops on a fault before the trials start.
class LoopError : public Error {
 public:
  using Error::Error;
};

// Thrown when the system refuses what a command needs: a file, folder or socket it cannot
// create, write or read back, the memory it needs, a program it cannot run.
class ResourceError : public Error {
 public:
  using Error::Error;
};

}  // namespace purkinje
