#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace purkinje::cerebellar {

ClimbingFibreEncoder::ClimbingFibreEncoder(const NetworkShape& shape, const ClimbingFibreParams& params,
                                           double step_s, std::uint64_t seed)
    : shape_(shape), params_(params), step_s_(step_s), rng_(seed), burst_left_(shape.pc_count(), 0) {
  if (!(params.rate_min_hz >= 0.0 && params.rate_max_hz >= params.rate_min_hz))
    throw ParameterError("climbing fibres: expected 0 <= rate_min_hz <= rate_max_hz");
  if (!(params.centre_min > 0.0 && params.centre_max >= params.centre_min))
    throw ParameterError("climbing fibres: expected 0 < centre_min <= centre_max");
  if (params.burst_max < 1) throw ParameterError("climbing fibres: burst_max: expected >= 1");
  if (!(step_s > 0.0)) throw ParameterError("climbing fibres: step: expected > 0");
  const std::size_t s = shape.cells_per_side;
  const double span = params.centre_max - params.centre_min;
  width_ = s > 1 ? span / static_cast<double>(s - 1) : span;
  if (!(width_ > 0.0)) width_ = params.centre_min;
  // rate_hz() never exceeds rmin + (rmax - rmin) * 1 in floating point (tanh <= 1 and
  // rounding is monotone); the 1e-12 margin covers the ulp error of expm1 itself.
  const double rate_ceiling_hz = params.rate_min_hz + (params.rate_max_hz - params.rate_min_hz) * 1.0;
  p_ceiling_ = -std::expm1(-rate_ceiling_hz * step_s) * (1.0 + 1e-12);
}

double ClimbingFibreEncoder::centre(std::size_t i) const noexcept {
  const std::size_t s = shape_.cells_per_side;
  if (s < 2) return params_.centre_min;
  return params_.centre_min + (params_.centre_max - params_.centre_min) * static_cast<double>(i) /
                                  static_cast<double>(s - 1);
}

double ClimbingFibreEncoder::rate_hz(std::size_t i, double error_magnitude) const noexcept {
  const double on = (std::tanh((error_magnitude - centre(i)) / width_) + 1.0) * 0.5;
  return params_.rate_min_hz + (params_.rate_max_hz - params_.rate_min_hz) * on;
}

int ClimbingFibreEncoder::burst_length(std::size_t i, double error_magnitude) const noexcept {
  const double n = std::floor(error_magnitude / centre(i));
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(params_.burst_max)));
}

std::size_t ClimbingFibreEncoder::encode(std::span<const double> error, std::span<std::uint32_t> out) noexcept {
  const std::size_t s = shape_.cells_per_side;
  std::size_t count = 0;
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    const double e = j < error.size() && std::isfinite(error[j]) ? error[j] : 0.0;
    for (std::size_t side = 0; side < 2; ++side) {
      const double magnitude = side == 0 ? std::max(e, 0.0) : std::max(-e, 0.0);
      for (std::size_t i = 0; i < s; ++i) {
        const std::size_t fibre = j * 2 * s + side * s + i;
        if (burst_left_[fibre] > 0) {
          --burst_left_[fibre];
          out[count++] = static_cast<std::uint32_t>(fibre);
          continue;
        }
        // Probability of at least one event of a Poisson process in one step; a draw above
        // every possible p (98 % of them) needs no tanh/expm1, and decides the same.
        const double u = rng_.uniform();
        if (u >= p_ceiling_) continue;
        const double p = -std::expm1(-rate_hz(i, magnitude) * step_s_);
        if (u < p) {
          burst_left_[fibre] = burst_length(i, magnitude) - 1;
          out[count++] = static_cast<std::uint32_t>(fibre);
        }
      }
    }
  }
  return count;
}

ClimbingFibreState ClimbingFibreEncoder::state() const {
  return {rng_.state(), std::vector<std::int32_t>(burst_left_.begin(), burst_left_.end())};
}

void ClimbingFibreEncoder::restore(const ClimbingFibreState& state) {
  if (state.burst_left.size() != burst_left_.size())
    throw WeightsFileError("climbing fibres: saved state holds " + std::to_string(state.burst_left.size()) +
                                " fibres, the network has " + std::to_string(burst_left_.size()));
  for (std::int32_t b : state.burst_left)
    if (b < 0 || b > params_.burst_max)
      throw WeightsFileError("climbing fibres: saved burst length " + std::to_string(b) + " outside [0, " +
                                  std::to_string(params_.burst_max) + "]");
  if (!rng_.set_state(state.rng)) throw WeightsFileError("climbing fibres: saved random state is all zero");
  std::copy(state.burst_left.begin(), state.burst_left.end(), burst_left_.begin());
}

void ClimbingFibreEncoder::reset(std::uint64_t seed) noexcept {
  rng_.reseed(seed);
  std::fill(burst_left_.begin(), burst_left_.end(), 0);
}

}  // namespace purkinje::cerebellar
