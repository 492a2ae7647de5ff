// libFuzzer target: the DDS configuration loader (config/dds/*.yaml: the wire, Cyclone's
// configuration, the approach, sim-robot's settings) on arbitrary bytes. A ConfigError is the
// expected answer to bad input; any other exception or a sanitizer report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/dds_config_file.hpp"
#include "purkinje/types/error.hpp"

namespace {

const std::string& dds_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("purkinje-fuzz-dds-" + std::to_string(::getpid()) + ".yaml")).string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dds_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  try {
    purkinje::app::load_dds_file(path);
  } catch (const purkinje::ConfigError&) {
  }
  return 0;
}
