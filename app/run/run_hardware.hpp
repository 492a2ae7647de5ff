// The second step of a run: the arm it runs on. `--hal sim`: the Simbody arm in this process,
// reset to the start pose; `--hal dds`: a robot (or `purkinje sim-robot`) over DDS, with the
// arm's kinematics for the plots; or a backend the caller owns (the tests' mock).
#pragma once

#include <memory>
#include <string>

#include "config/dds_config_file.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal_api/hardware_interface.hpp"
#include "run/run_input.hpp"
#include "trial/forward_kinematics.hpp"
#include "trial/in_process_arm.hpp"

namespace purkinje::app {

struct RunHardware {
  std::string kind;                       // sim | dds | a given backend's name, for summary.json
  std::unique_ptr<InProcessArm> arm;      // --hal sim
  std::unique_ptr<hal::DdsHardware> dds;  // --hal dds
  DdsFile dds_file;
  std::string cyclonedds_uri;             // the Cyclone configuration in effect (dds)
  ForwardKinematics fk;                   // for the end-effector plot; empty: none
  std::unique_ptr<TorqueHold> torque_hold; // the loop's hold on an arm without position mode; null: zero torque
  HardwareInterface* hardware = nullptr;  // the one of them the loop drives

  bool over_dds() const { return dds != nullptr; }
};

// Throws ConfigError (a DDS file or arm that does not fit the task), UrdfError or
// SimulationError naming the arm file, NoSimulatorError, DdsError naming the DDS file.
RunHardware open_hardware(const RunInput& input);

// A backend the caller owns and keeps alive for the run (tests: hal::MockHardware).
RunHardware given_hardware(HardwareInterface& hardware);

}  // namespace purkinje::app
