#include "run/controller_factory.hpp"

#include "purkinje/types/error.hpp"

namespace purkinje::app {

ControllerConfig base_controller_config(const HardwareInterface& hardware, const TaskConfig& task,
                                        const Trajectory& trajectory) {
  ControllerConfig config;
  config.dof = hardware.dof();
  config.period_s = task.sample_period_s;
  config.joint_names = hardware.joint_names();
  config.effort_limit_nm = hardware.effort_limit_nm();
  config.envelope = reference_envelope(trajectory);
  config.seed = task.seed;
  return config;
}

LoadedController ControllerFactory::make(const std::string& name_or_path) const {
  try {
    LoadedController plugin = LoadedController::load(name_or_path, default_plugin_search_path());
    const std::string key =
        task_.controllers.count(name_or_path) != 0 ? name_or_path : plugin.info().name;
    ControllerConfig config = base_;
    config.params = task_.parameters_for(key);
    plugin.configure(config);
    if (const auto untaken = config.params.untaken(); !untaken.empty()) {
      const auto& [param, origin] = untaken.front();
      throw ConfigError((origin.empty() ? task_.file : origin) + ": controllers." + key + "." + param +
                        ": unknown key (the " + plugin.info().name + " controller does not take it)");
    }
    return plugin;
  } catch (const PluginError& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace purkinje::app
