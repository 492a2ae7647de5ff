// Mossy-fibre receptive fields, climbing-fibre Poisson rates and bursts, DCN decoding.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/dcn_decoder.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/types/error.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

TEST(MossyFibres, NearestOfTenEvenlySpacedCentresClampedAtTheEnds) {
  const NetworkShape shape{1, 10, 1};
  const FieldRange r{-0.97, -0.55};  // s0's circle range (sheet)
  MossyFibreEncoder mf(shape, {JointFieldRanges{r, r, r, r}});
  const double spacing = (r.max - r.min) / 9;
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(mf.field(r.min + k * spacing, r), k);
    // Width half the spacing: each value belongs to the field within half a spacing.
    EXPECT_EQ(mf.field(r.min + k * spacing + 0.49 * spacing, r), k);
    EXPECT_EQ(mf.field(r.min + k * spacing - 0.49 * spacing, r), k);
  }
  EXPECT_EQ(mf.field(-5.0, r), 0u);
  EXPECT_EQ(mf.field(+5.0, r), 9u);
}

TEST(MossyFibres, OneFibreOfEachSubgroupFires) {
  const NetworkShape shape{2, 10, 1};
  const FieldRange r{0.0, 9.0};  // centres at the integers
  MossyFibreEncoder mf(shape, {JointFieldRanges{r, r, r, r}, JointFieldRanges{r, r, r, r}});
  JointVector qd{}, q{}, vd{}, v{};
  qd[0] = 1; q[0] = 2; vd[0] = 3; v[0] = 4;
  qd[1] = 5; q[1] = 6; vd[1] = 7; v[1] = 8;
  std::vector<std::uint32_t> out(8);
  mf.encode(qd, q, vd, v, out);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{1, 12, 23, 34, 40 + 5, 40 + 16, 40 + 27, 40 + 38}));
}

TEST(MossyFibres, RejectsAnEmptyRange) {
  EXPECT_THROW(MossyFibreEncoder(NetworkShape{1, 10, 1}, {JointFieldRanges{}}), purkinje::ParameterError);
}

TEST(ClimbingFibres, RateFollowsTheTanhProfile) {
  const NetworkShape shape{1, 10, 50};
  ClimbingFibreEncoder cf(shape, ClimbingFibreParams{}, 0.002, 1234);
  EXPECT_NEAR(cf.centre(0), 0.001, 1e-15);
  EXPECT_NEAR(cf.centre(49), 0.01, 1e-15);
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_NEAR(cf.rate_hz(i, cf.centre(i)), 5.5, 1e-12);  // tanh(0): the midpoint of [1, 10]
    EXPECT_NEAR(cf.rate_hz(i, 0.0), 1.0, 2e-4);           // "at zero error about 1 Hz"
    EXPECT_NEAR(cf.rate_hz(i, 1.0), 10.0, 1e-9);
  }
  EXPECT_EQ(cf.burst_length(0, 0.0), 1);
  EXPECT_EQ(cf.burst_length(0, 0.0035), 3);  // floor(3.5)
  EXPECT_EQ(cf.burst_length(0, 1.0), 6);
}

TEST(ClimbingFibres, SpikeCountsMatchThePoissonRateWithinFourSigma) {
  const NetworkShape shape{1, 10, 50};
  ClimbingFibreEncoder cf(shape, ClimbingFibreParams{}, 0.002, 1234);
  // e = +1.5e-3: bursts are single spikes (e / c_i < 2 for every centre >= 1e-3).
  const std::vector<double> error = {0.0015};
  std::vector<std::uint32_t> out(shape.pc_count());
  std::vector<long> count(shape.pc_count(), 0);
  const long steps = 100000;  // 200 s
  for (long n = 0; n < steps; ++n) {
    const std::size_t k = cf.encode(error, out);
    for (std::size_t i = 0; i < k; ++i) ++count[out[i]];
  }
  for (std::size_t fibre = 0; fibre < shape.pc_count(); ++fibre) {
    const std::size_t i = fibre % 50;
    const double magnitude = fibre < 50 ? 0.0015 : 0.0;
    const double p = -std::expm1(-cf.rate_hz(i, magnitude) * 0.002);
    const double mean = p * steps, sigma = std::sqrt(steps * p * (1 - p));
    EXPECT_NEAR(static_cast<double>(count[fibre]), mean, 4 * sigma) << "fibre " << fibre;
  }
}

TEST(ClimbingFibres, LargeErrorsFireBurstsOnConsecutiveSteps) {
  const NetworkShape shape{1, 10, 50};
  ClimbingFibreEncoder cf(shape, ClimbingFibreParams{}, 0.002, 1234);
  const std::vector<double> error = {-0.02};  // negative: the antagonist side, bursts of 6
  std::vector<std::uint32_t> out(shape.pc_count());
  std::vector<int> run_lengths;
  int run = 0;
  for (long n = 0; n < 20000; ++n) {
    const std::size_t k = cf.encode(error, out);
    bool fired = false;
    for (std::size_t i = 0; i < k; ++i) {
      fired |= out[i] == 50;  // first antagonist fibre, centre 1e-3: |e| / c = 20 -> 6
    }
    if (fired) {
      ++run;
    } else if (run > 0) {
      run_lengths.push_back(run);
      run = 0;
    }
  }
  ASSERT_GT(run_lengths.size(), 10u);
  // Back-to-back bursts merge into multiples of 6.
  for (int r : run_lengths) EXPECT_EQ(r % 6, 0) << r;
}

TEST(ClimbingFibres, SameSeedSameSpikes) {
  const NetworkShape shape{2, 10, 50};
  ClimbingFibreEncoder a(shape, ClimbingFibreParams{}, 0.002, 1234), b(shape, ClimbingFibreParams{}, 0.002, 1234);
  std::vector<std::uint32_t> oa(shape.pc_count()), ob(shape.pc_count());
  const std::vector<double> error = {0.004, -0.003};
  for (int n = 0; n < 5000; ++n) {
    const std::size_t ka = a.encode(error, oa), kb = b.encode(error, ob);
    ASSERT_EQ(ka, kb);
    for (std::size_t i = 0; i < ka; ++i) ASSERT_EQ(oa[i], ob[i]);
  }
}

// The encoder skips tanh/expm1 when the draw is above every possible probability; the
// straightforward generator (one exact p per fibre per step) must give the same spikes.
TEST(ClimbingFibres, SameSpikesAsTheStraightforwardGeneratorOverTheWholeErrorRange) {
  const NetworkShape shape{2, 10, 50};
  const double step_s = 0.002;
  ClimbingFibreEncoder cf(shape, ClimbingFibreParams{}, step_s, 1234);
  Xoshiro256 rng(1234);
  std::vector<int> burst_left(shape.pc_count(), 0);
  std::vector<std::uint32_t> out(shape.pc_count()), expected;
  long spikes = 0;
  const long steps = 50000;  // 100 s
  for (long n = 0; n < steps; ++n) {
    // A 1 Hz sweep of +-0.02 rad on joint 0 and half of it on joint 1, in antiphase: every
    // centre (1e-3..1e-2) is crossed on both sides, and bursts reach burst_max = 6.
    const double phase = 2.0 * M_PI * static_cast<double>(n) * step_s;
    const std::vector<double> error = {0.02 * std::sin(phase), -0.01 * std::sin(phase)};
    expected.clear();
    for (std::size_t j = 0; j < shape.joints; ++j) {
      for (std::size_t side = 0; side < 2; ++side) {
        const double magnitude = side == 0 ? std::max(error[j], 0.0) : std::max(-error[j], 0.0);
        for (std::size_t i = 0; i < shape.cells_per_side; ++i) {
          const std::size_t fibre = (j * 2 + side) * shape.cells_per_side + i;
          if (burst_left[fibre] > 0) {
            --burst_left[fibre];
            expected.push_back(static_cast<std::uint32_t>(fibre));
            continue;
          }
          const double p = -std::expm1(-cf.rate_hz(i, magnitude) * step_s);
          if (rng.uniform() < p) {
            burst_left[fibre] = cf.burst_length(i, magnitude) - 1;
            expected.push_back(static_cast<std::uint32_t>(fibre));
          }
        }
      }
    }
    const std::size_t k = cf.encode(error, out);
    ASSERT_EQ(k, expected.size()) << "step " << n;
    for (std::size_t i = 0; i < k; ++i) ASSERT_EQ(out[i], expected[i]) << "step " << n;
    spikes += static_cast<long>(k);
  }
  // 200 fibres at 1-10 Hz, with bursts, for 100 s: tens of thousands of spikes compared.
  EXPECT_GT(spikes, 200L * 100);
}

TEST(DcnDecoder, AgonistMinusAntagonistAveragedOverFifteenSteps) {
  const NetworkShape shape{2, 10, 2};
  DcnDecoder decoder(shape, {0.75, 1.0}, 15);
  // Joint 0: agonists fire 2 + 1, antagonists 1 + 0: net +2 per step. Joint 1: net -1.
  const std::vector<std::uint8_t> spikes = {2, 1, 1, 0, 0, 0, 1, 0};
  std::vector<double> torque(2);
  for (int n = 1; n <= 20; ++n) {
    decoder.update(spikes, torque);
    const double filled = std::min(n, 15) / 15.0;
    EXPECT_NEAR(torque[0], 0.75 * 2 * filled, 1e-12);
    EXPECT_NEAR(torque[1], 1.0 * -1 * filled, 1e-12);
  }
  const std::vector<std::uint8_t> silent(8, 0);
  for (int n = 1; n <= 15; ++n) decoder.update(silent, torque);
  EXPECT_EQ(torque[0], 0.0);
  EXPECT_EQ(torque[1], 0.0);
}

}  // namespace
