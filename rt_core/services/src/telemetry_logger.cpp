#include "purkinje/services/telemetry_logger.hpp"

#include "purkinje/types/error.hpp"

#include <stdio_ext.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace purkinje {
namespace {

constexpr auto kFlushInterval = std::chrono::milliseconds(500);
constexpr auto kIdleSleep = std::chrono::milliseconds(2);
constexpr std::size_t kFileBufferBytes = 1 << 20;

void append(std::string& line, double x) {
  char buf[32];
  // Shortest text that reads back to the same double.
  const auto result = std::to_chars(buf, buf + sizeof(buf), x);
  line.append(buf, result.ptr);
  line.push_back(',');
}

void append(std::string& line, std::uint64_t x) {
  char buf[24];
  const auto result = std::to_chars(buf, buf + sizeof(buf), x);
  line.append(buf, result.ptr);
  line.push_back(',');
}

}  // namespace

TelemetryLogger::TelemetryLogger(TelemetryRing& ring, std::string csv_path, std::vector<std::string> joint_names)
    : ring_(ring), csv_path_(std::move(csv_path)), joint_names_(std::move(joint_names)) {
  if (joint_names_.size() > kMaxJoints)
    throw ConfigError(csv_path_ + ": telemetry: " + std::to_string(joint_names_.size()) +
                             " joint names, at most " + std::to_string(kMaxJoints));
  file_ = std::fopen(csv_path_.c_str(), "w");
  if (file_ == nullptr)
    throw ResourceError(csv_path_ + ": cannot open telemetry CSV for writing: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, kFileBufferBytes);

  std::string header = "tick,time_s,compute_us";
  for (const char* column : {"q_", "qdot_", "effort_", "q_des_", "qdot_des_", "cmd_q_", "cmd_tau_"})
    for (const auto& joint : joint_names_) header += std::string(",") + column + joint;
  header += ",cmd_mode\n";
  std::fputs(header.c_str(), file_);
  flush();
  if (failed_) throw ResourceError(csv_path_ + ": cannot write the telemetry CSV: " + write_error());
  line_.reserve(64 + joint_names_.size() * 7 * 26);
}

std::string TelemetryLogger::write_error() const { return failed_ ? std::strerror(error_) : std::string(); }

void TelemetryLogger::flush() {
  if (file_ == nullptr) return;
  if (std::fflush(file_) != 0) return fail(errno);
  flushed_bytes_ = std::ftell(file_);
  flushed_rows_ = rows_.load(std::memory_order_relaxed);
}

// The bytes stdio still holds are dropped, not written after the cut: the file ends on a row.
void TelemetryLogger::fail(int error) {
  error_ = error;
  failed_ = true;
  __fpurge(file_);
  if (::ftruncate(::fileno(file_), flushed_bytes_) != 0) {
    // a device (/dev/full) or a file another process cut: nothing to cut back
  }
  std::fclose(file_);
  file_ = nullptr;
  rows_.store(flushed_rows_, std::memory_order_relaxed);
}

TelemetryLogger::~TelemetryLogger() {
  stop();
  if (file_ != nullptr) std::fclose(file_);
}


void TelemetryLogger::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] { run(); });
}

void TelemetryLogger::stop() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  // Also catches rows pushed when the logger never started.
  drain();
  flush();
}

void TelemetryLogger::run() {
  auto last_flush = std::chrono::steady_clock::now();
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    const std::size_t rows = drain();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= kFlushInterval) {
      flush();
      last_flush = now;
    }
    // The drain after seeing the flag takes every row pushed before stop() was called.
    if (stopping) return;
    if (rows == 0) std::this_thread::sleep_for(kIdleSleep);
  }
}

std::size_t TelemetryLogger::drain() {
  std::size_t rows = 0;
  while (ring_.try_pop(record_)) {
    if (file_ == nullptr) continue;  // after a write error: dropped, the ring kept from filling
    write_row(record_);
    if (file_ != nullptr) rows_.fetch_add(1, std::memory_order_relaxed);
    ++rows;
  }
  return rows;
}

void TelemetryLogger::write_row(const TickRecord& r) {
  const std::size_t n = joint_names_.size();
  line_.clear();
  append(line_, r.tick);
  append(line_, r.time_s);
  append(line_, r.compute_us);
  const JointVector* columns[] = {&r.state.position_rad,      &r.state.velocity_rad_s, &r.state.effort_nm,
                                  &r.reference.position_rad,  &r.reference.velocity_rad_s,
                                  &r.command.position_rad,    &r.command.torque_nm};
  for (const JointVector* column : columns)
    for (std::size_t j = 0; j < n; ++j) append(line_, (*column)[j]);
  line_ += to_string(r.command.mode);
  line_.push_back('\n');
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size()) fail(errno);
}

}  // namespace purkinje
