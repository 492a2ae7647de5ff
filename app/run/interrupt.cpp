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
  sigaction(SIGINT, &sa, &previous_int_);
  sigaction(SIGTERM, &sa, &previous_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  g_loop.store(nullptr);
}

bool interrupted() noexcept { return g_interrupted != 0; }

}  // namespace purkinje::app
