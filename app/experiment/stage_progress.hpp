// One progress bar over the stages of an experiment on stderr (redrawn on a terminal, a line
// every 30 s in a log), and a stage's progress as its folder shows it. Off-RT.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace purkinje::app {

// Rows of <stage_dir>/trials.csv so far (the header excluded).
std::uint64_t trials_done(const std::string& stage_dir);

class StageProgress {
 public:
  // `kept`: trials done by an earlier invocation (--resume), left out of the rate.
  StageProgress(std::uint64_t total, std::uint64_t kept);
  void show(std::uint64_t done, std::size_t stages_done, std::size_t stages, const std::string& running, bool force);
  void note(const std::string& line);

 private:
  std::uint64_t total_;
  std::uint64_t kept_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace purkinje::app
