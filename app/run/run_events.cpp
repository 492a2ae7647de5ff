#include "run/run_events.hpp"

#include <algorithm>

namespace purkinje::app {

std::uint64_t RunEventLog::trial_of(std::uint64_t tick) const {
  return tick < first_tick_ || ticks_per_trial_ == 0 ? 0 : (tick - first_tick_) / ticks_per_trial_;
}

void RunEventLog::collect(ControllerManager& manager, RunTotals& totals) {
  const ControllerManager::Snapshot s = manager.snapshot();
  const std::uint64_t fresh = s.events_total - seen_;
  const std::uint64_t kept = std::min<std::uint64_t>(fresh, s.events.size());
  totals.events_unrecorded += fresh - kept;
  for (auto e = s.events.end() - static_cast<std::ptrdiff_t>(kept); e != s.events.end(); ++e) {
    const RunFault event{trial_of(e->tick), e->tick, to_string(e->kind), e->from, e->to, e->detail};
    totals.events.push_back(event);
    if (e->kind != SwitchKind::kSwitched) totals.faults.push_back(event);
  }
  seen_ = s.events_total;
  totals.events_dropped = s.loop.events_dropped;
}

}  // namespace purkinje::app
