// libFuzzer target: the URDF chain loader (urdfdom, then our checks) and the walk between two
// links (`arm init`) on arbitrary XML.
// A UrdfError is the expected answer to bad input; anything else is a bug, and so is an
// accepted chain holding a non-finite number or a non-positive mass.
#include <unistd.h>

#include <cmath>
#include <console_bridge/console.h>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "purkinje/sim/urdf_chain.hpp"

namespace {

const std::string& urdf_path() {
  static const std::string path = [] {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // urdfdom's per-input chatter
    return (std::filesystem::temp_directory_path() / ("purkinje-fuzz-" + std::to_string(::getpid()) + ".urdf"))
        .string();
  }();
  return path;
}

void check_finite(double x) {
  if (!std::isfinite(x)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace purkinje::sim;
  const std::string& path = urdf_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  try {
    // The seeds' chain: base "world", joints "hinge" then "elbow".
    const Chain chain = load_urdf_chain(path, "world", {"hinge", "elbow"});
    for (const ChainJoint& j : chain.joints) {
      if (!(j.lumped.mass_kg > 0.0) || !(j.lower_rad < j.upper_rad) || !(j.effort_nm > 0.0)) std::abort();
      for (double x : j.origin_xyz_m) check_finite(x);
      for (double x : j.origin_rpy_rad) check_finite(x);
      for (double x : j.lumped.com_m) check_finite(x);
      for (double x : j.lumped.inertia_com_kgm2) check_finite(x);
      check_finite(j.velocity_rad_s);
    }
    for (double x : chain.tool_offset_m) check_finite(x);
  } catch (const purkinje::UrdfError&) {
  }
  try {
    // `arm init`'s walk from a tip up to the base: a chain found is never empty.
    if (chain_joints_between(path, "world", "tip").empty()) std::abort();
  } catch (const purkinje::UrdfError&) {
  }
  return 0;
}
