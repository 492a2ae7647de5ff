// Finds and loads controller plugins (shared libraries written with
// PURKINJE_CONTROLLER_PLUGIN). Off-RT only: allocates, throws, calls dlopen. Loading
// yields an object; it never touches a running loop.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/plugin_api/controller_interface.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {

struct PluginInfo {
  std::string name;
  std::string path;
  std::uint32_t abi_version = 0;  // 0 when the library could not be read
  std::string error;              // empty when the plugin is usable
};

// $PURKINJE_PLUGIN_PATH (colon-separated), then <dir of the executable>/../lib/purkinje/plugins,
// then the install directory.
std::vector<std::string> default_plugin_search_path();

// Every libpurkinje_*.so in the search path; a file that shadows an earlier one of the
// same name is left out, as load() would never pick it.
std::vector<PluginInfo> discover_plugins(const std::vector<std::string>& search_path);

class LoadedController {
 public:
  // `hold` means libpurkinje_hold.so in the search path; anything containing '/' or
  // ending in .so is a path. Throws PluginError.
  static LoadedController load(const std::string& name_or_path, const std::vector<std::string>& search_path);

  LoadedController(LoadedController&& other) noexcept;
  LoadedController& operator=(LoadedController&& other) noexcept;
  LoadedController(const LoadedController&) = delete;
  LoadedController& operator=(const LoadedController&) = delete;
  // Cleans up (if configured), destroys the controller through the plugin, then dlcloses.
  ~LoadedController();

  Controller& controller() noexcept { return *controller_; }
  const Controller& controller() const noexcept { return *controller_; }
  const PluginInfo& info() const noexcept { return info_; }

  // Throws PluginError "<path>: configure failed: <what>".
  void configure(const ControllerConfig& config);
  // Undoes configure; also done by the destructor. Throws PluginError.
  void cleanup();

 private:
  LoadedController() = default;
  void release() noexcept;

  PluginInfo info_;
  void* handle_ = nullptr;
  Controller* controller_ = nullptr;
  purkinje_destroy_controller_fn destroy_ = nullptr;
  bool configured_ = false;
};

}  // namespace purkinje
