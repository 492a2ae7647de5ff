#include "run/trials_csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

constexpr std::size_t kColumns = 16;  // kTrialsCsvHeader's
constexpr std::size_t kMaeJointColumns = 6;

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // an empty last cell
  return cells;
}

double number_cell(const std::string& cell, bool& ok) {
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size()) ok = false;
  return x;
}

TrialsCsvRow parse_row(const std::string& line, bool& ok) {
  const std::vector<std::string> c = cells_of(line);
  ok = c.size() == kColumns;
  TrialsCsvRow row;
  if (!ok) return row;
  row.trial = static_cast<std::uint64_t>(number_cell(c[0], ok));
  row.controller = c[2];
  TrialResult& r = row.result;
  r.mae_rad = number_cell(c[3], ok);
  r.mae_aligned_rad = number_cell(c[4], ok);
  for (std::size_t j = 0; j < kMaeJointColumns; ++j) r.mae_joint_rad[j] = number_cell(c[5 + j], ok);
  r.max_abs_err_rad = number_cell(c[11], ok);
  r.torque_rms_nm = number_cell(c[12], ok);
  row.overruns = static_cast<std::uint64_t>(number_cell(c[13], ok));
  r.tick_p99_us = number_cell(c[14], ok);
  row.faults = c[15];
  return row;
}

}  // namespace

TrialsCsv::TrialsCsv(std::string path, std::string task) : path_(std::move(path)), task_(std::move(task)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw ResourceError(path_ + ": cannot create: " + std::strerror(errno));
  write_whole(std::string(kTrialsCsvHeader) + "\n");
}

TrialsCsv::TrialsCsv(std::string path, std::string task, std::uint64_t keep_trials)
    : path_(std::move(path)), task_(std::move(task)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw ResourceError(path_ + ": cannot open to resume: " + std::strerror(errno));
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  // A last line without its newline is a row the crash tore: never data.
  const std::size_t whole = text.rfind('\n');
  std::istringstream lines(whole == std::string::npos ? std::string() : text.substr(0, whole + 1));
  std::string line;
  if (!std::getline(lines, line) || line != kTrialsCsvHeader)
    throw CheckpointError(path_ + ":1: expected the header '" + std::string(kTrialsCsvHeader) + "'");
  std::string kept_text = line + "\n";
  for (std::size_t number = 2; kept_.size() < keep_trials && std::getline(lines, line); ++number) {
    bool ok = true;
    TrialsCsvRow row = parse_row(line, ok);
    if (!ok || row.trial != kept_.size())
      throw CheckpointError(path_ + ":" + std::to_string(number) + ": expected the row of trial " +
                               std::to_string(kept_.size()) + " (" + std::to_string(kColumns) + " columns as the header), got '" +
                               line + "'");
    kept_.push_back(std::move(row));
    kept_text += line + "\n";
  }
  if (kept_.size() < keep_trials)
    throw CheckpointError(path_ + ": " + std::to_string(kept_.size()) + " trial rows, expected at least " +
                             std::to_string(keep_trials) + " (the checkpoint's trials)");
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) throw ResourceError(path_ + ": cannot open to resume: " + std::strerror(errno));
  // Rows after the checkpoint are cut: the resumed run plays those trials again.
  if (::ftruncate(fd_, static_cast<off_t>(kept_text.size())) != 0 ||
      ::lseek(fd_, 0, SEEK_END) < 0)
    throw ResourceError(path_ + ": cannot cut the rows after the checkpoint: " + std::strerror(errno));
}

TrialsCsv::~TrialsCsv() {
  if (fd_ >= 0) ::close(fd_);
}

// One write() per row: a reader (or a crash) sees the row whole or not at all, never half
// of one followed by the next.
void TrialsCsv::write_whole(const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw ResourceError(path_ + ": write failed (disk full?): " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
}

void TrialsCsv::append(std::uint64_t trial, const std::string& controller, const TrialResult& r,
                       std::uint64_t overruns, const std::string& faults) {
  std::string row = std::to_string(trial) + "," + task_ + "," + controller;
  const auto add = [&row](const char* format, double x) {
    char cell[40];
    std::snprintf(cell, sizeof cell, format, x);
    row += cell;
  };
  add(",%.9g", r.mae_rad);
  add(",%.9g", r.mae_aligned_rad);
  for (std::size_t j = 0; j < kMaeJointColumns; ++j) add(",%.9g", r.mae_joint_rad[j]);
  add(",%.9g", r.max_abs_err_rad);
  add(",%.9g", r.torque_rms_nm);
  row += ',';
  row += std::to_string(overruns);
  add(",%.4g", r.tick_p99_us);
  row += ',';
  for (char c : faults) row += c == ',' || c == '\n' ? ' ' : c;  // one cell, one line
  write_whole(row + "\n");
}

}  // namespace purkinje::app
