#include "run/controller_factory.hpp"

#include <set>

#include "config/path_util.hpp"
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

void ControllerFactory::check_parameter_blocks(const std::map<std::string, std::string>& registered) const {
  std::set<std::string> known;
  for (const auto& [spec, name] : registered) known.insert({spec, name});
  bool discovered = false;  // the search path is opened only for a block the run does not use
  for (const auto& [block, params] : task_.controllers) {
    if (known.count(block) != 0 || is_existing_file(block)) continue;
    if (!discovered) {
      for (const PluginInfo& info : discover_plugins(default_plugin_search_path()))
        if (info.error.empty()) known.insert(info.name);
      discovered = true;
      if (known.count(block) != 0) continue;
    }
    std::string expected;
    for (const std::string& k : known) expected += (expected.empty() ? "" : ", ") + k;
    const auto origin = task_.controller_origins.find(block);
    throw ConfigError((origin == task_.controller_origins.end() ? task_.file : origin->second) + ": controllers." +
                      block + ": names no controller of this run and no plugin on the search path, expected one of " +
                      expected + " (or a plugin's .so path)");
  }
}

}  // namespace purkinje::app
