// Saving and loading learned weights, and every way a file can be wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>
#include <algorithm>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

#include "controller_fixture.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/weights_file.hpp"
#include "purkinje/types/fnv1a64.hpp"

namespace {

using namespace purkinje::cerebellar;

class WeightsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("cerebellar_weights_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".bin"))
                .string();
    for (std::size_t i = 0; i < weights_.size(); ++i) weights_[i] = 0.001f * static_cast<float>(i);
    save_weights(path_, shape_, weights_, climbing_);
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::vector<char> bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void write(const std::vector<char>& b) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  // The error message of loading the file, or "" when it loads.
  std::string load_error(const NetworkShape& shape) const {
    std::vector<float> w(shape.gc_count() * shape.pc_count(), -1.0f);
    try {
      load_weights(path_, shape, w);
    } catch (const purkinje::WeightsFileError& e) {
      return e.what();
    }
    return "";
  }

  NetworkShape shape_{1, 2, 2};  // 16 GC x 4 PC
  std::vector<float> weights_ = std::vector<float>(16 * 4);
  ClimbingFibreState climbing_{{1, 2, 3, 4}, {0, 1, 2, 3}};
  std::string path_;
};

TEST_F(WeightsFile, RoundTrip) {
  std::vector<float> back(weights_.size(), -1.0f);
  const ClimbingFibreState climbing = load_weights(path_, shape_, back);
  EXPECT_EQ(back, weights_);
  EXPECT_EQ(climbing.rng, climbing_.rng);
  EXPECT_EQ(climbing.burst_left, climbing_.burst_left);
  EXPECT_EQ(bytes().size(), 48 + weights_.size() * 4 + 4 * 8 + 4 * 4 + 8);
}

// A file of version 1 (weights only, before the random state was saved) still loads.
TEST_F(WeightsFile, VersionOneLoadsWithoutAClimbingFibreState) {
  auto b = bytes();
  const std::size_t weights_end = 48 + weights_.size() * 4;
  b.resize(weights_end);
  b[8] = 1;
  const std::uint64_t sum = purkinje::fnv1a64(b.data(), b.size());
  b.insert(b.end(), reinterpret_cast<const char*>(&sum), reinterpret_cast<const char*>(&sum) + sizeof sum);
  write(b);
  std::vector<float> back(weights_.size(), -1.0f);
  EXPECT_TRUE(load_weights(path_, shape_, back).burst_left.empty());
  EXPECT_EQ(back, weights_);
}

// Opening a FIFO for reading waits for a writer: a `weights_in:` FIFO hung the configure.
TEST_F(WeightsFile, AFifoIsRefusedWithoutOpeningIt) {
  std::filesystem::remove(path_);
  ASSERT_EQ(::mkfifo(path_.c_str(), 0600), 0);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": expected a regular file, got a FIFO (named pipe)");
}

// Every message names the file and says what is wrong, exactly.
TEST_F(WeightsFile, Missing) {
  std::filesystem::remove(path_);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": cannot open for reading");
}

TEST_F(WeightsFile, Truncated) {
  auto b = bytes();
  const std::size_t whole = b.size();  // 48 header + 64 weights x 4 + 32 random state + 4 bursts x 4 + 8 = 360
  b.resize(whole - 5);
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": truncated: 355 bytes, expected 360");
  b.resize(20);
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": truncated: 20 bytes, shorter than the header");
}

TEST_F(WeightsFile, TrailingBytes) {
  auto b = bytes();
  b.push_back('x');
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": trailing bytes: 361 bytes, expected 360");
}

TEST_F(WeightsFile, NotAWeightsFile) {
  auto b = bytes();
  b[0] = 'X';
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": not a cerebellar weights file (bad magic)");
}

TEST_F(WeightsFile, WrongVersion) {
  auto b = bytes();
  b[8] = static_cast<char>(kWeightsFileVersion + 1);
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": version " +
                                    std::to_string(kWeightsFileVersion + 1) + ", expected 1 or " +
                                    std::to_string(kWeightsFileVersion));
}

TEST_F(WeightsFile, BadChecksum) {
  auto b = bytes();
  b[48 + 17] ^= 0x01;  // one bit of one weight
  write(b);
  EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": bad checksum (file corrupt)");
}

TEST_F(WeightsFile, WrongNetworkSize) {
  EXPECT_EQ(load_error(NetworkShape{1, 2, 3}),
            "cerebellar weights file " + path_ +
                ": network size joints=1 mf_per_variable=2 cells_per_side=2, expected joints=1 mf_per_variable=2 "
                "cells_per_side=3");
}

// The checksum proves the bytes are those written, not that they are weights: a NaN spreads
// through every purkinje cell its granule cell feeds at the first spike.
TEST_F(WeightsFile, NonFiniteWeightsWithAValidChecksumAreRefused) {
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    auto b = bytes();
    std::memcpy(b.data() + 48 + 17 * 4, &bad, sizeof bad);  // weight 17: granule 17 / 4 PC = 4, purkinje 1
    const std::uint64_t sum = purkinje::fnv1a64(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, sizeof sum);
    write(b);
    EXPECT_EQ(load_error(shape_), "cerebellar weights file " + path_ + ": not loaded: weight 17 (granule 4, purkinje 1) is " +
                                      std::to_string(bad) + ", expected finite weights");
  }
}

TEST_F(WeightsFile, NonFiniteWeightsAreNeverSaved) {
  const auto before = bytes();
  std::vector<float> w = weights_;
  w[63] = -std::numeric_limits<float>::infinity();
  try {
    save_weights(path_, shape_, w, climbing_);
    ADD_FAILURE() << "saved an infinite weight";
  } catch (const purkinje::WeightsFileError& e) {
    EXPECT_EQ(std::string(e.what()), "cerebellar weights file " + path_ +
                                         ": not saved: weight 63 (granule 15, purkinje 3) is -inf, expected finite weights");
  }
  EXPECT_EQ(bytes(), before);  // the last good file stands
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
}

TEST_F(WeightsFile, AFailedLoadLeavesTheWeightsUntouched) {
  auto b = bytes();
  b[48 + 17] ^= 0x01;
  write(b);
  std::vector<float> w(weights_.size(), -1.0f);
  EXPECT_THROW(load_weights(path_, shape_, w), purkinje::WeightsFileError);
  for (float x : w) EXPECT_EQ(x, -1.0f);
}

// The plugin API's save_state / load_state: what --resume restores is the saved network,
// bit for bit, and a file of another network size leaves the present weights as they were.
TEST(ControllerState, LoadStateRestoresTheSavedWeightsBitForBit) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("cerebellar_state_" + std::to_string(::getpid()) + ".bin")).string();
  CerebellarController saved;
  saved.configure(test::small_config());
  std::span<float> w = saved.network()->weights();
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1e-3f * static_cast<float>(i % 97) + 1e-9f;  // not the initial value
  ASSERT_TRUE(saved.save_state(path));

  CerebellarController restored;
  restored.configure(test::small_config());
  ASSERT_TRUE(restored.load_state(path));
  const std::span<const float> a = saved.network()->weights(), b = restored.network()->weights();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0);

  purkinje::ControllerConfig other = test::small_config();
  other.params.set_numbers("cells_per_side", {4});
  CerebellarController smaller;
  smaller.configure(other);
  const std::vector<float> before(smaller.network()->weights().begin(), smaller.network()->weights().end());
  EXPECT_THROW(smaller.load_state(path), purkinje::WeightsFileError);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), smaller.network()->weights().begin()));
  std::filesystem::remove(path);
}

// What --resume needs of the climbing fibres: after a restore the encoder draws exactly what
// the saved one would have drawn next, whatever its own seed; without it, another stream.
TEST(ControllerState, ARestoredClimbingFibreStateContinuesTheSameStream) {
  const NetworkShape shape{2, 4, 10};  // 40 climbing fibres
  ClimbingFibreEncoder saved(shape, ClimbingFibreParams{}, 0.002, 7);
  std::vector<std::uint32_t> a(shape.pc_count()), b(shape.pc_count()), c(shape.pc_count());
  const auto error = [](std::size_t step) {  // sweeps every fibre's centre on both sides
    const double e = 0.012 * std::sin(0.01 * static_cast<double>(step));
    return std::vector<double>{e, -e};
  };
  for (std::size_t k = 0; k < 500; ++k) saved.encode(error(k), a);
  ClimbingFibreEncoder restored(shape, ClimbingFibreParams{}, 0.002, 99), fresh(shape, ClimbingFibreParams{}, 0.002, 99);
  restored.restore(saved.state());
  bool fresh_differs = false;
  std::size_t spikes = 0;
  for (std::size_t k = 500; k < 3000; ++k) {
    const std::size_t na = saved.encode(error(k), a), nb = restored.encode(error(k), b), nc = fresh.encode(error(k), c);
    ASSERT_EQ(na, nb) << "step " << k;
    ASSERT_TRUE(std::equal(a.begin(), a.begin() + na, b.begin())) << "step " << k;
    fresh_differs = fresh_differs || na != nc || !std::equal(a.begin(), a.begin() + na, c.begin());
    spikes += na;
  }
  EXPECT_GT(spikes, 0u);
  EXPECT_TRUE(fresh_differs);
  ClimbingFibreState zero = saved.state();
  zero.rng = {0, 0, 0, 0};
  EXPECT_THROW(restored.restore(zero), purkinje::WeightsFileError);
}

TEST(ControllerState, LoadStateBeforeConfigureSaysItHasNone) {
  CerebellarController c;
  EXPECT_FALSE(c.load_state("/nonexistent"));
}

}  // namespace
