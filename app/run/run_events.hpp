// The loop's switch, fault and stale-state events, gathered for summary.json. The manager is
// the loop's one event reader (a `ctl status` drains the loop too), so events are taken from
// its history by count: an event that left the history before it was collected is counted,
// never silently lost.
#pragma once

#include <cstdint>

#include "purkinje/services/controller_manager.hpp"
#include "run/run_summary.hpp"

namespace purkinje::app {

class RunEventLog {
 public:
  // `first_tick`: the loop tick of trial 0's first sample; an event's trial follows from its tick.
  RunEventLog(std::uint64_t first_tick, std::uint64_t ticks_per_trial)
      : first_tick_(first_tick), ticks_per_trial_(ticks_per_trial) {}

  // Off-RT. Appends the events since the last call to totals.events (and the faults among
  // them, everything but a requested switch, to totals.faults).
  void collect(ControllerManager& manager, RunTotals& totals);
  std::uint64_t trial_of(std::uint64_t tick) const;
  // When trial 0 starts later than planned (after a start approach).
  void set_first_tick(std::uint64_t tick) noexcept { first_tick_ = tick; }
  // Ticks run between trials (a re-approach): the trials after them start that much later.
  void skip_ticks(std::uint64_t ticks) noexcept { first_tick_ += ticks; }

 private:
  std::uint64_t first_tick_;
  std::uint64_t ticks_per_trial_;
  std::uint64_t seen_ = 0;
};

}  // namespace purkinje::app
