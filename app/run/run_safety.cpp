#include "run/run_safety.hpp"

#include <cmath>
#include <cstdio>

#include "run/start_approach.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

CommandGuardConfig command_bounds(const TaskConfig& task) {
  CommandGuardConfig bounds{task.max_torque_rate_nm_s, true, {}};
  const std::vector<double> limits = velocity_limits_rad_s(task);
  for (std::size_t j = 0; j < limits.size() && j < kMaxJoints; ++j)
    bounds.max_position_rate_rad_s[j] = kVelocityLimitRejectRatio * limits[j];
  return bounds;
}

bool use_hold_fallback(const TaskConfig& task, ControlLoop& loop) {
  if (task.fallback_given || !loop.can_hold()) return false;
  return loop.set_hold_fallback(true).is_ok();
}

Status approach_pose(ControlLoop& loop, HardwareInterface& hardware, const ControllerConfig& config,
                     const JointVector& target, const ApproachSettings& settings, double period_s,
                     std::uint64_t& ticks) {
  JointState now;
  hardware.read(now);
  const double ramp_s = approach_ramp_s(now, target, settings.max_speed_rad_s);
  StartApproach approach(target, ramp_s);
  approach.configure(config);
  const Status set = loop.set_controller(&approach);
  if (!set) return set;
  ticks = static_cast<std::uint64_t>(std::ceil((ramp_s + settings.settle_s) / period_s));
  std::fprintf(stderr, "purkinje: moving to the start pose (%.1f s ramp, %.1f s settle)\n", ramp_s, settings.settle_s);
  const std::uint64_t before = loop.ticks_done();
  const Status moved = loop.run_ticks(ticks);
  ticks = loop.ticks_done() - before;
  loop.set_controller(nullptr);  // `approach` goes out of scope: the loop must not keep it
  return moved;
}

Status reapproach(ControlLoop& loop, HardwareInterface& hardware, const ControllerConfig& config,
                  const JointVector& start, const ApproachSettings& settings, double period_s, std::uint64_t trial,
                  RunTotals& totals, std::uint64_t& ticks) {
  Controller* resume = loop.active_controller();
  TickObserver* observer = loop.observer();
  TelemetryRing* telemetry = loop.telemetry();
  loop.set_observer(nullptr);
  loop.set_telemetry(nullptr);
  const std::uint64_t tick = loop.ticks_done();
  const Status moved = approach_pose(loop, hardware, config, start, settings, period_s, ticks);
  loop.set_observer(observer);
  loop.set_telemetry(telemetry);
  if (moved && resume != nullptr) loop.set_controller(resume);
  const std::string to = resume != nullptr ? resume->name() : kLoopHoldName;
  totals.faults.push_back({trial, tick, "reapproach", kLoopHoldName, to,
                           "held after stale state: moved back to the trial's start, then handed back"});
  totals.events.push_back(totals.faults.back());
  std::fprintf(stderr, "purkinje: warning: trial %llu: state came back after a stale episode: re-approached the "
                       "start before handing back to %s\n",
               static_cast<unsigned long long>(trial), to.c_str());
  return moved;
}

std::string trial_faults(const RunTotals& totals, std::uint64_t trial) {
  std::string out;
  for (const RunFault& f : totals.faults) {
    if (f.trial != trial) continue;
    if (!out.empty()) out += ';';
    out += f.kind + (f.to.empty() ? "" : ">" + f.to);
  }
  return out;
}

}  // namespace purkinje::app
