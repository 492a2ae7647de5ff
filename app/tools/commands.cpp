#include "tools/commands.hpp"

#include <cstdio>

#include "purkinje/services/plugin_loader.hpp"

namespace purkinje::app {

int list_plugins() {
  const std::vector<std::string> path = default_plugin_search_path();
  const std::vector<PluginInfo> plugins = discover_plugins(path);
  std::printf("search path:");
  for (const std::string& dir : path) std::printf(" %s", dir.c_str());
  std::printf("\n");
  if (plugins.empty()) std::printf("no controller plugins found\n");
  for (const PluginInfo& p : plugins) {
    if (p.error.empty())
      std::printf("%-12s abi %u  %s\n", p.name.c_str(), p.abi_version, p.path.c_str());
    else
      std::printf("%-12s FAILED  %s: %s\n", p.name.c_str(), p.path.c_str(), p.error.c_str());
  }
  return 0;
}

}  // namespace purkinje::app
