// libFuzzer target: the parameter file an arm's `dynamics:` names (written by identify-dynamics)
// on arbitrary bytes, read for the default Baxter arm. A ConfigError is the expected answer to
// bad input; any other exception or a sanitizer report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/identified_dynamics_file.hpp"
#include "purkinje/types/error.hpp"

namespace {

const std::string& parameters_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("purkinje-fuzz-dynamics-" + std::to_string(::getpid()) + ".yaml"))
          .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = parameters_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  static const purkinje::sim::ArmConfig arm;  // Baxter's left arm with its S1 assist spring
  try {
    purkinje::app::load_identified_dynamics(path, arm, "arm.yaml:1:11");
  } catch (const purkinje::ConfigError&) {
  }
  return 0;
}
