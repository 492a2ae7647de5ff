// Saving and loading learned weights, and every way a file can be wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "purkinje/cerebellar/weights_file.hpp"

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
    save_weights(path_, shape_, weights_);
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
    } catch (const WeightsFileError& e) {
      return e.what();
    }
    return "";
  }

  NetworkShape shape_{1, 2, 2};  // 16 GC x 4 PC
  std::vector<float> weights_ = std::vector<float>(16 * 4);
  std::string path_;
};

TEST_F(WeightsFile, RoundTrip) {
  std::vector<float> back(weights_.size(), -1.0f);
  load_weights(path_, shape_, back);
  EXPECT_EQ(back, weights_);
  EXPECT_EQ(bytes().size(), 48 + weights_.size() * 4 + 8);
}

TEST_F(WeightsFile, Missing) {
  std::filesystem::remove(path_);
  EXPECT_NE(load_error(shape_).find("cannot open"), std::string::npos);
}

TEST_F(WeightsFile, Truncated) {
  auto b = bytes();
  b.resize(b.size() - 5);
  write(b);
  const std::string e = load_error(shape_);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find(path_), std::string::npos) << e;
  b.resize(20);
  write(b);
  EXPECT_NE(load_error(shape_).find("truncated"), std::string::npos);
}

TEST_F(WeightsFile, NotAWeightsFile) {
  auto b = bytes();
  b[0] = 'X';
  write(b);
  EXPECT_NE(load_error(shape_).find("bad magic"), std::string::npos);
}

TEST_F(WeightsFile, WrongVersion) {
  auto b = bytes();
  b[8] = static_cast<char>(kWeightsFileVersion + 1);
  write(b);
  EXPECT_NE(load_error(shape_).find("version 2, expected 1"), std::string::npos) << load_error(shape_);
}

TEST_F(WeightsFile, BadChecksum) {
  auto b = bytes();
  b[48 + 17] ^= 0x01;  // one bit of one weight
  write(b);
  EXPECT_NE(load_error(shape_).find("bad checksum"), std::string::npos);
}

TEST_F(WeightsFile, WrongNetworkSize) {
  const std::string e = load_error(NetworkShape{1, 2, 3});
  EXPECT_NE(e.find("network size"), std::string::npos) << e;
  EXPECT_NE(e.find("cells_per_side=2"), std::string::npos) << e;
}

TEST_F(WeightsFile, AFailedLoadLeavesTheWeightsUntouched) {
  auto b = bytes();
  b[48 + 17] ^= 0x01;
  write(b);
  std::vector<float> w(weights_.size(), -1.0f);
  EXPECT_THROW(load_weights(path_, shape_, w), WeightsFileError);
  for (float x : w) EXPECT_EQ(x, -1.0f);
}

}  // namespace
