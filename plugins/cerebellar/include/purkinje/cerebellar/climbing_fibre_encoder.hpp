// Climbing fibres: the instructive signal. Per joint, the positive part of the error drives
// the first S fibres, the negative part the other S; fibre i (centre c_i evenly spread over
// [centre_min, centre_max]) is Poisson at rmin + (rmax - rmin)(tanh((|e| - c_i)/w) + 1)/2,
// w = spacing of the centres, and each firing is a burst of clamp(|e|/c_i, 1, burst_max)
// spikes on consecutive steps (the authors' generator).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"

namespace purkinje::cerebellar {

struct ClimbingFibreParams {
  double rate_min_hz = 1.0;
  double rate_max_hz = 10.0;
  double centre_min = 0.001;
  double centre_max = 0.01;
  int burst_max = 6;
};

// Where the encoder's random stream and its bursts in progress stand (saved with the weights).
struct ClimbingFibreState {
  std::array<std::uint64_t, 4> rng{};
  std::vector<std::int32_t> burst_left;  // per fibre
};

class ClimbingFibreEncoder {
 public:
  ClimbingFibreEncoder() = default;
  // Off-RT; throws ParameterError on inconsistent parameters.
  ClimbingFibreEncoder(const NetworkShape& shape, const ClimbingFibreParams& params, double step_s,
                       std::uint64_t seed);

  // Centre of fibre `i` within its side, and its firing rate for an error magnitude.
  double centre(std::size_t i) const noexcept;
  double rate_hz(std::size_t i, double error_magnitude) const noexcept;
  // Burst length of a firing of fibre `i` at this error magnitude.
  int burst_length(std::size_t i, double error_magnitude) const noexcept;

  // RT: the fibres firing this step for the per-joint errors; writes their indices into
  // `out` (size >= pc_count) and returns how many.
  std::size_t encode(std::span<const double> error, std::span<std::uint32_t> out) noexcept;

  void reset(std::uint64_t seed) noexcept;

  // Off-RT. restore throws WeightsFileError on a state of another size or an all-zero stream.
  ClimbingFibreState state() const;
  void restore(const ClimbingFibreState& state);

 private:
  NetworkShape shape_;
  ClimbingFibreParams params_;
  double step_s_ = 0.002;
  double width_ = 1.0;
  double p_ceiling_ = 1.0;  // above the firing probability at any error
  Xoshiro256 rng_;
  std::vector<int> burst_left_;
};

}  // namespace purkinje::cerebellar
