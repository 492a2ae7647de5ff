// Ctrl-C and SIGTERM during a run: the handler asks the loop to stop at the end of its tick
// (an atomic store, all a handler may do) and notes the interrupt. The previous handlers come
// back when the guard goes.
#pragma once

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
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// Whether SIGINT or SIGTERM came since the last guard was made.
bool interrupted() noexcept;

}  // namespace purkinje::app
