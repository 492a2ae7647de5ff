#include "run/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace purkinje::app {

Progress::Progress(std::uint64_t total)
    : total_(total == 0 ? 1 : total), tty_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

void Progress::update(std::uint64_t done, double mae_rad) {
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta_s = done == 0 ? 0.0 : elapsed_s / static_cast<double>(done) * static_cast<double>(total_ - done);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total_);
    std::fprintf(stderr, "\r[%.*s%*s] trial %llu/%llu  MAE %.4f rad  ETA %.0f s ", filled,
                 "##############################", kWidth - filled, "", static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), mae_rad, eta_s);
    drawn_ = true;
  } else {
    const std::uint64_t step = 20 * done / total_;  // 5 % steps
    if (step == last_step_ && done != total_) return;
    last_step_ = step;
    std::fprintf(stderr, "trial %llu/%llu  MAE %.4f rad  ETA %.0f s\n", static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), mae_rad, eta_s);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_ && drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace purkinje::app
