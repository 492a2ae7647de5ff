// Drains a TelemetryRing into a CSV file on its own thread. The loop only try_push()es,
// so it never waits for the disk; the file is flushed at least once a second, so a
// crash loses about a second of rows.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "purkinje/loop/control_loop.hpp"

namespace purkinje {

class TelemetryLogger {
 public:
  // Off-RT. Opens (truncates) the file and writes the header; throws ResourceError
  // naming the file when it cannot.
  TelemetryLogger(TelemetryRing& ring, std::string csv_path, std::vector<std::string> joint_names);
  TelemetryLogger(const TelemetryLogger&) = delete;
  TelemetryLogger& operator=(const TelemetryLogger&) = delete;
  ~TelemetryLogger();

  void start();
  // Drains everything pushed so far, joins the thread and flushes. Idempotent.
  void stop();

  std::uint64_t rows_written() const noexcept { return rows_.load(std::memory_order_relaxed); }
  const std::string& path() const noexcept { return csv_path_; }

 private:
  void run();
  std::size_t drain();
  void write_row(const TickRecord& record);

  TelemetryRing& ring_;
  std::string csv_path_;
  std::vector<std::string> joint_names_;
  std::FILE* file_ = nullptr;
  std::string line_;
  TickRecord record_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0};
};

}  // namespace purkinje
