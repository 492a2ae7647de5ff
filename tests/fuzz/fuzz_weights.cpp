// libFuzzer target: the cerebellum's weights file (its learned state: header, PF-PC weights,
// climbing-fibre state, checksum) on arbitrary bytes, for a small network whose seeds stay
// small. A WeightsFileError is the expected answer to bad input; anything else is a bug, and so
// is a loaded file whose weights are not finite.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "purkinje/cerebellar/weights_file.hpp"

namespace {

// The seeds' network: 1 joint, 2 receptive fields per variable (16 granule cells), 1 cell per side.
const purkinje::cerebellar::NetworkShape kShape{1, 2, 1};

const std::string& weights_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("purkinje-fuzz-weights-" + std::to_string(::getpid()) + ".bin")).string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = weights_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  std::vector<float> weights(kShape.gc_count() * kShape.pc_count());
  try {
    const purkinje::cerebellar::ClimbingFibreState climbing = purkinje::cerebellar::load_weights(path, kShape, weights);
    for (float w : weights)
      if (!std::isfinite(w)) std::abort();
    if (!climbing.burst_left.empty() && climbing.burst_left.size() != kShape.pc_count()) std::abort();
  } catch (const purkinje::WeightsFileError&) {
  }
  return 0;
}
