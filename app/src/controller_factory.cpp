#include "controller_factory.hpp"

#include "config_error.hpp"

namespace purkinje::app {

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
