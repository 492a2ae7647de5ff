#include "run/live_topics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace purkinje::app {

LiveTopics::LiveTopics(hal::DdsHardware& dds, TickObserver* inner, double loop_rate_hz, double live_rate_hz)
    : dds_(dds),
      inner_(inner),
      every_(std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(loop_rate_hz / live_rate_hz)))),
      thread_([this] { run(); }) {}

LiveTopics::~LiveTopics() {
  running_.store(false, std::memory_order_relaxed);
  thread_.join();
}

void LiveTopics::on_tick(const TickRecord& record) noexcept {
  if (inner_ != nullptr) inner_->on_tick(record);
  if (ticks_++ % every_ != 0) return;
  Sample s;
  for (std::size_t j = 0; j < record.state.dof; ++j)
    s.error_rad[j] = record.reference.position_rad[j] - record.state.position_rad[j];
  s.command = record.command;
  if (!ring_.try_push(s)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

// Polled: waking a sleeping thread would be a system call on the RT thread.
void LiveTopics::run() {
  Sample s;
  while (running_.load(std::memory_order_relaxed)) {
    while (ring_.try_pop(s)) dds_.publish_live(s.error_rad, s.command);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace purkinje::app
