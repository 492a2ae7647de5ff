#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <chrono>
#include <cerrno>
#include <cstring>

#include "../support/file_size_limit.hpp"
#include <vector>

#include "purkinje/services/telemetry_logger.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string field; std::getline(ss, field, ',');) out.push_back(field);
  return out;
}

class TelemetryLoggerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("purkinje_telemetry_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv"))
                .string();
    ring_ = std::make_unique<TelemetryRing>();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  TickRecord record(std::uint64_t tick) {
    TickRecord r;
    r.tick = tick;
    r.time_s = 0.002 * static_cast<double>(tick);
    r.compute_us = 1.25;
    r.state.dof = 2;
    r.state.position_rad = {0.5, -0.25};
    r.command.mode = CommandMode::kTorque;
    r.command.torque_nm = {3.0, -4.5};
    return r;
  }

  std::string path_;
  std::unique_ptr<TelemetryRing> ring_;
};

TEST_F(TelemetryLoggerTest, WritesHeaderAndOneRowPerRecord) {
  {
    TelemetryLogger logger(*ring_, path_, {"s0", "s1"});
    for (std::uint64_t t = 0; t < 3; ++t) ASSERT_TRUE(ring_->try_push(record(t)));
    logger.start();
    logger.stop();
    EXPECT_EQ(logger.rows_written(), 3u);
  }
  const auto lines = read_lines(path_);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0],
            "tick,time_s,compute_us,q_s0,q_s1,qdot_s0,qdot_s1,effort_s0,effort_s1,q_des_s0,q_des_s1,"
            "qdot_des_s0,qdot_des_s1,cmd_q_s0,cmd_q_s1,cmd_tau_s0,cmd_tau_s1,cmd_mode");
  const auto row = split(lines[3]);
  ASSERT_EQ(row.size(), 3u + 7 * 2 + 1);
  EXPECT_EQ(row[0], "2");
  EXPECT_DOUBLE_EQ(std::stod(row[1]), 0.004);
  EXPECT_DOUBLE_EQ(std::stod(row[2]), 1.25);
  EXPECT_DOUBLE_EQ(std::stod(row[3]), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(row[4]), -0.25);
  EXPECT_DOUBLE_EQ(std::stod(row[15]), 3.0);
  EXPECT_DOUBLE_EQ(std::stod(row[16]), -4.5);
  EXPECT_EQ(row[17], "torque");
}

TEST_F(TelemetryLoggerTest, StopDrainsRowsPushedWhileRunning) {
  constexpr std::uint64_t kRows = 5000;
  {
    TelemetryLogger logger(*ring_, path_, {"a", "b"});
    logger.start();
    for (std::uint64_t t = 0; t < kRows; ++t) ASSERT_TRUE(ring_->try_push(record(t)));
    logger.stop();
    EXPECT_EQ(logger.rows_written(), kRows);
  }
  const auto lines = read_lines(path_);
  ASSERT_EQ(lines.size(), kRows + 1);
  EXPECT_EQ(split(lines.back())[0], std::to_string(kRows - 1));
}

// A full disk tore telemetry.csv mid-row and nobody was told. Now the failed flush is seen,
// the file is cut back to its last whole flushed row and the error is kept for the run's warning.
TEST_F(TelemetryLoggerTest, AWriteErrorCutsTheFileBackToWholeRowsAndIsReported) {
  constexpr std::uint64_t kFirst = 100, kMore = 5000;
  TelemetryLogger logger(*ring_, path_, {"a", "b"});
  for (std::uint64_t t = 0; t < kFirst; ++t) ASSERT_TRUE(ring_->try_push(record(t)));
  logger.start();
  // The logger flushes every 500 ms: past that, the first rows are on disk, whole.
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ASSERT_EQ(std::filesystem::file_size(path_), [&] {
    std::uintmax_t n = 0;
    for (const std::string& line : read_lines(path_)) n += line.size() + 1;
    return n;
  }());
  {
    // Room for a few more rows only (a row here is ~100 bytes): the next flush fails midway.
    purkinje::testing::FileSizeLimit full(std::filesystem::file_size(path_) + 1000);
    ASSERT_TRUE(full.ok());
    for (std::uint64_t t = kFirst; t < kFirst + kMore;)
      if (ring_->try_push(record(t))) ++t;
    logger.stop();
  }
  EXPECT_EQ(logger.write_error(), std::strerror(EFBIG));
  EXPECT_EQ(logger.rows_written(), kFirst);
  const auto lines = read_lines(path_);
  ASSERT_EQ(lines.size(), kFirst + 1);
  EXPECT_EQ(split(lines.back()).size(), split(lines.front()).size());
  EXPECT_EQ(split(lines.back())[0], std::to_string(kFirst - 1));
}

TEST_F(TelemetryLoggerTest, AFullDiskAtTheHeaderIsAResourceError) {
  try {
    TelemetryLogger logger(*ring_, "/dev/full", {"a"});
    FAIL() << "no exception";
  } catch (const purkinje::ResourceError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write the telemetry CSV: " + std::string(std::strerror(ENOSPC)));
  }
}

TEST_F(TelemetryLoggerTest, UnwritablePathIsNamed) {
  const std::string bad = "/nonexistent-dir/telemetry.csv";
  try {
    TelemetryLogger logger(*ring_, bad, {"a"});
    FAIL() << "no exception";
  } catch (const purkinje::ResourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ": cannot open telemetry CSV", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace purkinje
