#include "run/interrupt.hpp"

#include <atomic>

namespace purkinje::app {

namespace {

// The signal handler's only way to the loop; request_stop is an atomic store.
std::atomic<ControlLoop*> g_loop{nullptr};
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int) {
  g_interrupted = 1;
  if (ControlLoop* loop = g_loop.load()) loop->request_stop();
}

}  // namespace

InterruptGuard::InterruptGuard(ControlLoop& loop) {
  g_interrupted = 0;
  g_loop.store(&loop);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  for (std::size_t i = 0; i < kInterruptSignals.size(); ++i) sigaction(kInterruptSignals[i], &sa, &previous_[i]);
}

InterruptGuard::~InterruptGuard() {
  for (std::size_t i = 0; i < kInterruptSignals.size(); ++i) sigaction(kInterruptSignals[i], &previous_[i], nullptr);
  g_loop.store(nullptr);
}

bool interrupted() noexcept { return g_interrupted != 0; }

}  // namespace purkinje::app
