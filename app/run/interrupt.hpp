// Ctrl-C, SIGTERM and the other signals whose default would end the run unwritten (SIGHUP: the
// terminal closed; SIGQUIT; SIGUSR1; SIGPIPE: stdout or stderr piped into a reader that quit)
// during a run: the handler asks the loop to stop at the end of its tick (an atomic store, all
// a handler may do) and notes the interrupt, so the wrap-up writes summary.json and removes the
// socket as after Ctrl-C. The previous handlers come back when the guard goes.
#pragma once

#include <array>
#include <csignal>

#include "purkinje/loop/control_loop.hpp"

namespace purkinje::app {

class InterruptGuard {
 public:
  explicit InterruptGuard(ControlLoop& loop);
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  std::array<struct sigaction, 6> previous_{};
};

// The signals a guard handles, in its order.
inline constexpr std::array<int, 6> kInterruptSignals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGPIPE};

// Whether one of them came since the last guard was made.
bool interrupted() noexcept;

}  // namespace purkinje::app
