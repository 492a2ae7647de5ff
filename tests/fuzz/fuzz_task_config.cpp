// libFuzzer target: the task loader (YAML reader, task and arm files) on arbitrary bytes.
// A ConfigError is the expected answer to bad input; any other exception or a sanitizer
// report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/task_config.hpp"
#include "purkinje/types/error.hpp"

namespace fs = std::filesystem;

namespace {

// <tmp>/tasks/task.yaml beside links to the shipped arm, URDF and trajectories, so a seed
// copied from config/tasks/ (paths ../arm/..., ../trajectories/...) loads unchanged.
const std::string& task_path() {
  static const std::string path = [] {
    const fs::path root = fs::temp_directory_path() / ("purkinje-fuzz-task-" + std::to_string(::getpid()));
    fs::create_directories(root / "tasks");
    for (const char* dir : {"arm", "baxter", "trajectories"}) {
      const fs::path link = root / dir;
      if (!fs::exists(link)) fs::create_directory_symlink(fs::path(PURKINJE_CONFIG_DIR) / dir, link);
    }
    return (root / "tasks" / "task.yaml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = task_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  try {
    purkinje::app::load_task(path);
  } catch (const purkinje::ConfigError&) {
  }
  return 0;
}
