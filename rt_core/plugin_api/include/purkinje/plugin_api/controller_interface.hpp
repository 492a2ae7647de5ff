// The controller plugin API. Lifecycle after ros2_control, callback discipline after
// libfranka:  configure (off-RT, may allocate/throw) -> activate (RT-safe, bumpless)
// -> update (RT, every tick) -> deactivate (RT-safe) -> cleanup (off-RT).
// A plugin is a shared library that exports the four C symbols declared below;
// PURKINJE_CONTROLLER_PLUGIN writes them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/plugin_api/parameters.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje {

// Bump on any change to the types or virtual functions below.
inline constexpr std::uint32_t kControllerAbiVersion = 2;  // 2: load_state

// What the desired trajectory spans, per joint; encoders (e.g. mossy fibres) size
// their receptive fields from it unless their parameters say otherwise.
struct ReferenceEnvelope {
  JointVector position_min_rad{};
  JointVector position_max_rad{};
  JointVector velocity_min_rad_s{};
  JointVector velocity_max_rad_s{};
};

struct ControllerConfig {
  std::size_t dof = 0;
  double period_s = 0.002;
  std::vector<std::string> joint_names;
  JointVector effort_limit_nm{};
  ReferenceEnvelope envelope;
  std::uint64_t seed = 0;
  ParameterSet params;
};

struct UpdateInput {
  double time_s = 0.0;    // since activation of the loop
  double period_s = 0.0;  // nominal control period
  const JointState* state = nullptr;
  const JointReference* reference = nullptr;
};

class Controller {
 public:
  virtual ~Controller() = default;

  virtual const char* name() const noexcept = 0;
  // The command interface this controller claims; the loop checks the HAL offers it.
  virtual CommandMode claimed_interface() const noexcept = 0;

  // Off-RT. Size all memory here. Throws (ParameterError or std::exception) on bad input.
  virtual void configure(const ControllerConfig& config) = 0;
  // RT-safe. Start from the arm's present state and the command last sent, so the
  // first command continues the last one (bumpless transfer).
  virtual Status activate(const JointState& state, const JointCommand& last_command) noexcept = 0;
  // RT. Never allocates, locks, logs, throws or makes a system call.
  virtual Status update(const UpdateInput& input, JointCommand& command) noexcept = 0;
  // RT-safe. Keeps learned state, so a later activate continues from it.
  virtual void deactivate() noexcept = 0;
  // Off-RT. Releases what configure acquired.
  virtual void cleanup() = 0;

  // Off-RT. Persist / restore learned state; false when the controller has none.
  virtual bool save_state(const std::string& /*path*/) const { return false; }
  // Off-RT, after configure, before activate. False when the controller has no state to
  // restore; throws (naming the file and what is wrong) when the file does not fit.
  virtual bool load_state(const std::string& /*path*/) { return false; }
};

}  // namespace purkinje

extern "C" {
using purkinje_abi_version_fn = std::uint32_t (*)();
using purkinje_controller_name_fn = const char* (*)();
using purkinje_create_controller_fn = purkinje::Controller* (*)();
using purkinje_destroy_controller_fn = void (*)(purkinje::Controller*);
}

#define PURKINJE_PLUGIN_EXPORT __attribute__((visibility("default")))

// Exports the plugin entry points for `Class` under the name `name_literal`.
#define PURKINJE_CONTROLLER_PLUGIN(Class, name_literal)                                              \
  extern "C" PURKINJE_PLUGIN_EXPORT std::uint32_t purkinje_abi_version() {                           \
    return ::purkinje::kControllerAbiVersion;                                                        \
  }                                                                                                  \
  extern "C" PURKINJE_PLUGIN_EXPORT const char* purkinje_controller_name() { return name_literal; }   \
  extern "C" PURKINJE_PLUGIN_EXPORT ::purkinje::Controller* purkinje_create_controller() {           \
    return new Class();                                                                              \
  }                                                                                                  \
  extern "C" PURKINJE_PLUGIN_EXPORT void purkinje_destroy_controller(::purkinje::Controller* c) {    \
    delete c;                                                                                        \
  }
