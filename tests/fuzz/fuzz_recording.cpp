// libFuzzer target: a recording of the real arm (validate-dynamics' CSV: angles, velocities
// and torques per joint, an optional time column) on arbitrary bytes. A RecordingError is the
// expected answer to bad input; anything else is a bug, and so is a recording read with a
// sample period that is not a positive number.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "purkinje/sim/dynamics_recording.hpp"
#include "purkinje/types/error.hpp"

namespace {

const std::string& recording_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("purkinje-fuzz-recording-" + std::to_string(::getpid()) + ".csv")).string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = recording_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  try {
    // The seeds' joints: two of Baxter's, to keep them small.
    const purkinje::sim::DynamicsRecording r = purkinje::sim::read_recording_csv(path, {"s0", "s1"});
    if (!(r.sample_period_s > 0.0) || !std::isfinite(r.sample_period_s)) std::abort();
  } catch (const purkinje::RecordingError&) {
  }
  return 0;
}
