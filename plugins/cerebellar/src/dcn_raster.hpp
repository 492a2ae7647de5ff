// The DCN raster of Figs. 4-6: every DCN spike in three windows of steps (the initial,
// intermediate and final stages of learning). Memory is sized at configure; record() runs
// on the RT path (a copy into that memory, nothing else); write() is off-RT.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "purkinje/plugin_api/parameters.hpp"

namespace purkinje::cerebellar {

class DcnRaster {
 public:
  static constexpr std::size_t kWindows = 3;

  DcnRaster() = default;  // off: records nothing
  // Parameters dcn_raster_steps ([first step of each window, by the controller's update
  // count from 0]; absent: off) and dcn_raster_window_steps (default 1000, a 2 s trial).
  // Throws ParameterError naming the key.
  DcnRaster(const ParameterSet& p, std::size_t dcn_count);

  bool enabled() const noexcept { return window_steps_ > 0; }
  // RT: the step's spike count per DCN (length dcn_count); counts the step.
  void record(std::span<const std::uint8_t> dcn_spikes) noexcept;
  // Off-RT. CSV "window,step,dcn" with one row per spike (dcn 0.. in the network's order:
  // per joint, agonists then antagonists). Throws ResourceError naming the file.
  void write(const std::string& path) const;

 private:
  std::vector<std::uint64_t> starts_;
  std::size_t window_steps_ = 0;
  std::size_t dcn_count_ = 0;
  std::uint64_t step_ = 0;
  std::vector<std::uint8_t> spikes_;  // [window][step in window][dcn]
};

}  // namespace purkinje::cerebellar
