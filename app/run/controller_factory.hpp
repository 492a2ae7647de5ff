// Loads and configures controller plugins for one arm and task: the run's own controllers
// before it starts and `purkinje ctl --run DIR load PATH` while it runs (off-RT either way;
// const and free of shared state, so the control channel's thread may call it).
#pragma once

#include <map>
#include <string>

#include "config/task_config.hpp"
#include "purkinje/hal_api/hardware_interface.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

// The arm-and-task part of every controller's configuration: the HAL's joints and limits,
// the task's period and seed, the trajectory's envelope.
ControllerConfig base_controller_config(const HardwareInterface& hardware, const TaskConfig& task,
                                        const Trajectory& trajectory);

class ControllerFactory {
 public:
  // `base`: the arm and task part of every controller's configuration; params are per plugin.
  ControllerFactory(const TaskConfig& task, ControllerConfig base) : task_(task), base_(std::move(base)) {}

  // A plugin name (`hold`) or .so path, configured with the task's `controllers.<name>`
  // (the name as given when the task lists it, else the plugin's own). Throws ConfigError
  // with the loader's one line or the task's key the plugin does not take.
  LoadedController make(const std::string& name_or_path) const;

  // Every `controllers.<name>` block names a controller of the run (`registered`: as the task
  // names it -> the plugin's name), a plugin on the search path (for `ctl load`) or a .so file:
  // a misspelled block would be ignored whole. Throws ConfigError naming the block.
  void check_parameter_blocks(const std::map<std::string, std::string>& registered) const;

 private:
  const TaskConfig& task_;
  ControllerConfig base_;
};

}  // namespace purkinje::app
