#include "dcn_raster.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace purkinje::cerebellar {

DcnRaster::DcnRaster(const ParameterSet& p, std::size_t dcn_count) {
  const std::size_t window = static_cast<std::size_t>(p.integer("dcn_raster_window_steps", 1000, 1, 1'000'000));
  if (!p.has("dcn_raster_steps")) return;
  const std::vector<double> starts = p.numbers("dcn_raster_steps", kWindows, {}, 0, 1e15);
  for (double s : starts) starts_.push_back(static_cast<std::uint64_t>(s));
  window_steps_ = window;
  dcn_count_ = dcn_count;
  spikes_.assign(kWindows * window_steps_ * dcn_count_, 0);
}

void DcnRaster::record(std::span<const std::uint8_t> dcn_spikes) noexcept {
  const std::uint64_t step = step_++;
  if (window_steps_ == 0) return;
  const std::size_t n = std::min(dcn_spikes.size(), dcn_count_);
  for (std::size_t w = 0; w < starts_.size(); ++w) {
    if (step < starts_[w] || step >= starts_[w] + window_steps_) continue;
    std::uint8_t* row = spikes_.data() + (w * window_steps_ + (step - starts_[w])) * dcn_count_;
    std::copy_n(dcn_spikes.data(), n, row);
  }
}

void DcnRaster::write(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw ResourceError(path + ": cannot create the DCN raster: " + std::strerror(errno));
  std::fprintf(f, "window,step,dcn\n");
  for (std::size_t w = 0; w < starts_.size(); ++w)
    for (std::size_t k = 0; k < window_steps_; ++k)
      for (std::size_t i = 0; i < dcn_count_; ++i)
        if (spikes_[(w * window_steps_ + k) * dcn_count_ + i] != 0)
          std::fprintf(f, "%zu,%llu,%zu\n", w, static_cast<unsigned long long>(starts_[w] + k), i);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw ResourceError(path + ": write error on the DCN raster");
}

}  // namespace purkinje::cerebellar
