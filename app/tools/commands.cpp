#include "tools/commands.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "purkinje/services/plugin_loader.hpp"

#ifndef PURKINJE_CONFIG_DIR
#define PURKINJE_CONFIG_DIR "config"
#endif

namespace purkinje::app {

namespace {

// ./config when run from the source tree, else the source tree the program was built from,
// else (copied to a board) <exe>/../share/purkinje/config as `cmake --install` lays it out.
std::string config_file(const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path local = fs::path("config") / relative;
  if (fs::exists(local)) return local.string();
  const fs::path built = fs::path(PURKINJE_CONFIG_DIR) / relative;
  if (fs::exists(built)) return built.string();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return built.string();
  const fs::path installed = exe.parent_path().parent_path() / "share" / "purkinje" / "config" / relative;
  return fs::exists(installed) ? installed.string() : built.string();
}

}  // namespace

std::string default_arm_file() { return config_file("arm/baxter_left.yaml"); }
std::string default_urdf_file() { return config_file("baxter/baxter.urdf"); }
std::string default_dds_file() { return config_file("dds/robot.yaml"); }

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
