#include "config/config_paths.hpp"

#include <filesystem>

#ifndef PURKINJE_CONFIG_DIR
#define PURKINJE_CONFIG_DIR "config"
#endif

namespace purkinje::app {

namespace fs = std::filesystem;

std::string config_file(const std::string& relative) {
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

std::string default_arm_file() { return config_file("arm/baxter_left.yaml"); }
std::string default_urdf_file() { return config_file("baxter/baxter.urdf"); }
std::string default_dds_file() { return config_file("dds/robot.yaml"); }

std::string config_dir() { return fs::path(default_arm_file()).parent_path().parent_path().string(); }
std::string default_task_file() { return (fs::path(config_dir()) / "tasks" / "circle.yaml").string(); }

}  // namespace purkinje::app
