// libFuzzer target: the sweep file reader (`experiment sweep`) on arbitrary bytes. A
// ConfigError is the expected answer to bad input; any other exception or a sanitizer report
// is a bug. The points' task files are read by the task loader, which fuzz_task_config covers.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "experiment/sweep_file.hpp"
#include "purkinje/types/error.hpp"

namespace fs = std::filesystem;

namespace {

// <tmp>/sweeps/sweep.yaml beside a link to the shipped tasks, so a seed naming
// ../tasks/circle.yaml loads it.
const std::string& sweep_path() {
  static const std::string path = [] {
    const fs::path root = fs::temp_directory_path() / ("purkinje-fuzz-sweep-" + std::to_string(::getpid()));
    fs::create_directories(root / "sweeps");
    for (const char* dir : {"tasks", "arm", "baxter", "trajectories"}) {
      const fs::path link = root / dir;
      if (!fs::exists(link)) fs::create_directory_symlink(fs::path(PURKINJE_CONFIG_DIR) / dir, link);
    }
    return (root / "sweeps" / "sweep.yaml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = sweep_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  try {
    purkinje::app::load_sweep(path);
  } catch (const purkinje::ConfigError&) {
  }
  return 0;
}
