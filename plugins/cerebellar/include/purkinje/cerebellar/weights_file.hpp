// Learned PF-PC weights on disk. Layout (little-endian): magic "PKJCEREB", u32 version,
// u32 zero, u64 joints, u64 mf_per_variable, u64 cells_per_side, u64 weight count,
// float32 weights [gc][pc], from version 2 the climbing fibres' u64 random state[4] and
// i32 burst left[pc], then u64 FNV-1a-64 of every byte before it. Version 1 files still load.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::cerebellar {

inline constexpr std::uint32_t kWeightsFileVersion = 2;

// Off-RT. Writes `path` (through a temporary file renamed into place); throws WeightsFileError.
void save_weights(const std::string& path, const NetworkShape& shape, std::span<const float> weights,
                  const ClimbingFibreState& climbing);
// Off-RT. Fills `weights` from `path` and returns the file's climbing-fibre state (no fibres
// in a version-1 file); throws WeightsFileError naming the file and what is wrong (missing,
// truncated, not a weights file, wrong version, wrong size, bad checksum).
ClimbingFibreState load_weights(const std::string& path, const NetworkShape& shape, std::span<float> weights);

}  // namespace purkinje::cerebellar
