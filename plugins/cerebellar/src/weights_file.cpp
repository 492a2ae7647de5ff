#include "purkinje/cerebellar/weights_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "purkinje/types/fnv1a64.hpp"
#include "purkinje/types/regular_file.hpp"

namespace purkinje::cerebellar {
namespace {

static_assert(std::endian::native == std::endian::little, "the weights file is little-endian");

constexpr char kMagic[8] = {'P', 'K', 'J', 'C', 'E', 'R', 'E', 'B'};

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t zero;
  std::uint64_t joints, mf_per_variable, cells_per_side, weight_count;
};
static_assert(sizeof(Header) == 48);

std::span<const std::byte> bytes_of(const void* p, std::size_t n) { return {static_cast<const std::byte*>(p), n}; }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw WeightsFileError("cerebellar weights file " + path + ": " + what);
}

// A NaN or infinite weight spreads through every purkinje cell it feeds on the first spike:
// refused when saved and when loaded, whatever the checksum says.
void check_finite(const std::string& path, const NetworkShape& shape, std::span<const float> weights,
                  const char* when) {
  const auto bad = std::find_if(weights.begin(), weights.end(), [](float w) { return !std::isfinite(w); });
  if (bad == weights.end()) return;
  const std::size_t i = static_cast<std::size_t>(bad - weights.begin());
  fail(path, std::string(when) + ": weight " + std::to_string(i) + " (granule " + std::to_string(i / shape.pc_count()) +
                 ", purkinje " + std::to_string(i % shape.pc_count()) + ") is " + std::to_string(*bad) +
                 ", expected finite weights");
}

}  // namespace

void save_weights(const std::string& path, const NetworkShape& shape, std::span<const float> weights,
                  const ClimbingFibreState& climbing) {
  if (weights.size() != shape.gc_count() * shape.pc_count())
    fail(path, "weights do not match the network size (" + std::to_string(weights.size()) + " for " +
                   std::to_string(shape.gc_count()) + " GC x " + std::to_string(shape.pc_count()) + " PC)");
  if (climbing.burst_left.size() != shape.pc_count())
    fail(path, "climbing-fibre state of " + std::to_string(climbing.burst_left.size()) + " fibres for " +
                   std::to_string(shape.pc_count()) + " PC");
  check_finite(path, shape, weights, "not saved");
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kWeightsFileVersion;
  h.joints = shape.joints;
  h.mf_per_variable = shape.mf_per_variable;
  h.cells_per_side = shape.cells_per_side;
  h.weight_count = weights.size();
  const std::span<const std::byte> parts[] = {
      bytes_of(&h, sizeof h), bytes_of(weights.data(), weights.size_bytes()),
      bytes_of(climbing.rng.data(), sizeof climbing.rng),
      bytes_of(climbing.burst_left.data(), climbing.burst_left.size() * sizeof(std::int32_t))};
  std::uint64_t sum = kFnv1a64Offset;
  for (const auto& part : parts) sum = fnv1a64(part.data(), part.size(), sum);

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot open " + tmp + " for writing");
    for (const auto& part : parts)
      out.write(reinterpret_cast<const char*>(part.data()), static_cast<std::streamsize>(part.size()));
    out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
    if (!out.flush()) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);  // no torn temporary beside the last good file
      fail(path, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path, "cannot rename " + tmp + ": " + ec.message());
}

ClimbingFibreState load_weights(const std::string& path, const NetworkShape& shape, std::span<float> weights) {
  if (const std::string what = not_a_regular_file(path); !what.empty() && what != "missing")
    fail(path, "expected a regular file, got " + what);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open for reading");
  const auto size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  Header h{};
  if (size < sizeof h) fail(path, "truncated: " + std::to_string(size) + " bytes, shorter than the header");
  in.read(reinterpret_cast<char*>(&h), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) fail(path, "not a cerebellar weights file (bad magic)");
  if (h.version != 1 && h.version != kWeightsFileVersion)
    fail(path, "version " + std::to_string(h.version) + ", expected 1 or " + std::to_string(kWeightsFileVersion));
  if (h.joints != shape.joints || h.mf_per_variable != shape.mf_per_variable ||
      h.cells_per_side != shape.cells_per_side || h.weight_count != weights.size())
    fail(path, "network size joints=" + std::to_string(h.joints) + " mf_per_variable=" +
                   std::to_string(h.mf_per_variable) + " cells_per_side=" + std::to_string(h.cells_per_side) +
                   ", expected joints=" + std::to_string(shape.joints) + " mf_per_variable=" +
                   std::to_string(shape.mf_per_variable) + " cells_per_side=" + std::to_string(shape.cells_per_side));
  ClimbingFibreState climbing;
  if (h.version >= 2) climbing.burst_left.resize(shape.pc_count());
  const std::size_t climbing_bytes =
      h.version >= 2 ? sizeof climbing.rng + climbing.burst_left.size() * sizeof(std::int32_t) : 0;
  const std::size_t expected = sizeof h + weights.size_bytes() + climbing_bytes + sizeof(std::uint64_t);
  if (size != expected)
    fail(path, (size < expected ? "truncated: " : "trailing bytes: ") + std::to_string(size) + " bytes, expected " +
                   std::to_string(expected));
  // Read into a scratch copy so a corrupt file leaves the present weights untouched.
  std::vector<float> scratch(weights.size());
  std::uint64_t stored = 0;
  in.read(reinterpret_cast<char*>(scratch.data()), static_cast<std::streamsize>(weights.size_bytes()));
  if (h.version >= 2) {
    in.read(reinterpret_cast<char*>(climbing.rng.data()), sizeof climbing.rng);
    in.read(reinterpret_cast<char*>(climbing.burst_left.data()),
            static_cast<std::streamsize>(climbing.burst_left.size() * sizeof(std::int32_t)));
  }
  in.read(reinterpret_cast<char*>(&stored), sizeof stored);
  if (!in) fail(path, "read failed");
  std::uint64_t sum = fnv1a64(scratch.data(), weights.size_bytes(), fnv1a64(&h, sizeof h));
  if (h.version >= 2) {
    sum = fnv1a64(climbing.rng.data(), sizeof climbing.rng, sum);
    sum = fnv1a64(climbing.burst_left.data(), climbing.burst_left.size() * sizeof(std::int32_t), sum);
  }
  if (sum != stored) fail(path, "bad checksum (file corrupt)");
  check_finite(path, shape, scratch, "not loaded");
  std::memcpy(weights.data(), scratch.data(), weights.size_bytes());
  return climbing;
}

}  // namespace purkinje::cerebellar
