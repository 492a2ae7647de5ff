// Drains a TelemetryRing into a CSV file on its own thread. The loop only try_push()es,
// so it never waits for the disk; the file is flushed every 500 ms, so a crash loses about
// half a second of rows, and a write error (a full disk) cuts it back to the last flush.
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

  // Rows in the file; after a write error, the whole rows flushed before it.
  std::uint64_t rows_written() const noexcept { return rows_.load(std::memory_order_relaxed); }
  // Empty, or why writing stopped ("No space left on device"): the file is then cut back to its
  // last whole flushed row (a full disk never leaves a torn row) and later rows are dropped.
  // Read after stop().
  std::string write_error() const;
  const std::string& path() const noexcept { return csv_path_; }

 private:
  void run();
  std::size_t drain();
  void write_row(const TickRecord& record);
  void flush();
  void fail(int error);

  TelemetryRing& ring_;
  std::string csv_path_;
  std::vector<std::string> joint_names_;
  std::FILE* file_ = nullptr;
  std::string line_;
  TickRecord record_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0};
  long flushed_bytes_ = 0;           // the file's length at the last good flush: whole rows
  std::uint64_t flushed_rows_ = 0;
  int error_ = 0;                    // errno of the first failed write; the logger thread's, then stop()'s
  std::atomic<bool> failed_{false};
};

}  // namespace purkinje
