// libFuzzer target: the trajectory reader and the velocity-limit check on arbitrary text.
// A ConfigError is the expected answer to bad input; anything else is a bug.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "purkinje/types/error.hpp"
#include "trial/trajectory.hpp"

namespace {

const std::string& trajectory_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("purkinje-fuzz-trajectory-" + std::to_string(::getpid()) + ".txt"))
          .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace purkinje;
  using namespace purkinje::app;
  const std::string& path = trajectory_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  // Baxter's left arm: joint names and the URDF's <limit velocity>, rad/s.
  static const std::vector<std::string> names = {"left_s0", "left_s1", "left_e0", "left_e1",
                                                 "left_w0", "left_w1", "left_w2"};
  static const std::vector<double> limits = {1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0};
  // and its <limit lower/upper>, rad.
  static const std::vector<double> lower = {-1.70168, -2.147, -3.05418, -0.05, -3.059, -1.5708, -3.059};
  static const std::vector<double> upper = {1.70168, 1.047, 3.05418, 2.618, 3.059, 2.094, 3.059};
  try {
    // Two segments of two samples: the smallest task with a boundary and a step in each.
    const Trajectory t = make_trajectory(path, "", 0.002, 2, 2, kArmDof);
    for (const JointReference& s : t.samples)
      for (std::size_t j = 0; j < t.dof; ++j)
        if (!std::isfinite(s.position_rad[j]) || !std::isfinite(s.velocity_rad_s[j])) std::abort();
    check_velocity_limits(t, path, names, limits);
    check_position_limits(t, path, names, lower, upper);
  } catch (const ConfigError&) {
  }
  return 0;
}
