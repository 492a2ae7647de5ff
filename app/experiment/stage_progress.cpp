#include "experiment/stage_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace purkinje::app {

namespace fs = std::filesystem;

// Rows of trials.csv so far (the header excluded): the stage's progress.
std::uint64_t trials_done(const std::string& stage_dir) {
  std::ifstream in((fs::path(stage_dir) / "trials.csv").string());
  std::uint64_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines > 0 ? lines - 1 : 0;
}

StageProgress::StageProgress(std::uint64_t total, std::uint64_t kept)
    : total_(total == 0 ? 1 : total), kept_(kept), tty_(::isatty(STDERR_FILENO) == 1) {}

void StageProgress::show(std::uint64_t done, std::size_t stages_done, std::size_t stages, const std::string& running,
                         bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  if (!tty_ && !force && now - last_ < std::chrono::seconds(30)) return;
  last_ = now;
  const double eta_s = done <= kept_ ? 0.0
                                     : elapsed_s / static_cast<double>(done - kept_) *
                                           static_cast<double>(total_ - std::min(done, total_));
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * std::min(done, total_) / total_);
  std::fprintf(stderr, "%s[%.*s%*s] %llu/%llu trials  %zu/%zu stages  %.0f s  ETA %.0f s  %s%s", tty_ ? "\r\033[K" : "",
               filled, "##############################", kWidth - filled, "", static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total_), stages_done, stages, elapsed_s, eta_s, running.c_str(),
               tty_ ? "" : "\n");
  std::fflush(stderr);
}

void StageProgress::note(const std::string& line) {
  std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", line.c_str());
  std::fflush(stderr);
}

}  // namespace purkinje::app
