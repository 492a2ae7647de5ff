// TaskRun::finish: what a run leaves behind once its trials are over.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "run/checkpoint.hpp"
#include "run/checkpoint_resume.hpp"
#include "run/child_program.hpp"
#include "run/dds_run_record.hpp"
#include "run/interrupt.hpp"
#include "run/plots.hpp"
#include "run/task_run.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

}  // namespace

void TaskRun::finish() {
  events_.collect(manager_, totals_);
  totals_.controllers = manager_.snapshot().loaded;
  collect_telemetry();
  if (in_.resume) shift_to_whole_run(totals_, in_.first_trial, tick_offset_);
  record_estop();
  totals_.overruns = loop_.overruns() - overruns_at_start_;
  totals_.stale_ticks = loop_.stale_ticks();
  if (totals_.stale_ticks > 0)
    std::fprintf(stderr, "purkinje: warning: no fresh state for %llu ticks; the loop held (see summary.json faults)\n",
                 static_cast<unsigned long long>(totals_.stale_ticks));
  if (hw_.over_dds()) record_dds(hw_.dds_file, hw_.cyclonedds_uri, *hw_.dds, totals_);
  totals_.telemetry_dropped = loop_.telemetry_dropped();
  const fs::path state = fs::path(out_dir_) / "controller_state.bin";
  totals_.controller_state_saved = primary_->save_state(state.string());
  // A state file an earlier process left (a resumed run's first part) would contradict summary.json.
  std::error_code ec;
  if (!totals_.controller_state_saved) fs::remove(state, ec);
  write_summary();
  if (in_.options.hooks != nullptr) in_.options.hooks->finished(totals_);
  if (totals_.trials_completed > 0) plot();
  std::fprintf(stderr, "purkinje: %s%llu/%llu trials of %s with %s in %.1f s (%.1fx real time); MAE first %.4f, last %.4f rad; %s\n",
               totals_.interrupted ? "interrupted after " : "",
               static_cast<unsigned long long>(totals_.trials_completed),
               static_cast<unsigned long long>(totals_.trials_requested), in_.task.name.c_str(),
               in_.controller_name.c_str(), totals_.wall_time_s,
               totals_.wall_time_s > 0 ? totals_.simulated_time_s / totals_.wall_time_s : 0.0,
               mean_mae(totals_.results, 1, true, false), mean_mae(totals_.results, 1, false, false), out_dir_.c_str());
  trials_csv_.reset();
  logger_.reset();
  interrupt_.reset();
}

// The logger stopped and its rows counted; a resumed run's rows merged into telemetry.csv.
void TaskRun::collect_telemetry() {
  loop_.set_telemetry(nullptr);
  if (!logger_) return;
  logger_->stop();
  totals_.telemetry_rows = logger_->rows_written();
  totals_.telemetry_error = logger_->write_error();
  if (!totals_.telemetry_error.empty())
    std::fprintf(stderr, "purkinje: warning: %s: write failed (%s): it holds the first %llu rows, whole; the rest "
                 "were dropped\n", logger_->path().c_str(), totals_.telemetry_error.c_str(),
                 static_cast<unsigned long long>(totals_.telemetry_rows));
  if (!in_.resume) return;
  try {
    merge_resumed_telemetry(out_dir_, in_.resume->progress.ticks_done, tick_offset_, in_.task.sample_period_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "purkinje: warning: telemetry of the resumed run left in %s: %s\n", kResumedTelemetryName,
                 e.what());
  }
}

// The e-stop as summary.json records it: in the faults and the events, with its trial.
void TaskRun::record_estop() {
  if (!loop_.estopped()) return;
  totals_.estopped = true;
  totals_.estop_tick = static_cast<std::uint64_t>(static_cast<std::int64_t>(loop_.estop_tick()) + tick_offset_);
  totals_.estop_trial = in_.first_trial + (loop_.estop_tick() - std::min(loop_.estop_tick(), ticks_at_start_)) /
                                              in_.task.samples_per_trial;
  std::string in_charge = in_.controller_name;  // the last switch or hand-over before it says who was
  for (const RunFault& e : totals_.events)
    if (e.tick <= totals_.estop_tick && !e.to.empty()) in_charge = e.to;
  const bool by_watchdog = std::any_of(totals_.faults.begin(), totals_.faults.end(),
                                       [](const RunFault& f) { return f.kind == "memory"; });
  const RunFault estop{totals_.estop_trial, totals_.estop_tick, "estop", in_charge, kLoopHoldName,
                       by_watchdog ? "emergency stop by the memory watchdog: the loop held the arm from then on"
                                   : "emergency stop from the control channel: the loop held the arm from then on"};
  totals_.faults.push_back(estop);
  totals_.events.push_back(estop);
  std::fprintf(stderr, "purkinje: emergency stop at trial %llu (tick %llu): the arm was held from then on\n",
               static_cast<unsigned long long>(totals_.estop_trial), static_cast<unsigned long long>(totals_.estop_tick));
}

void TaskRun::write_summary() {
  write_file_atomically((fs::path(out_dir_) / "summary.json").string(),
                        summary_json(in_.task, in_.controller_name, primary_info_, rt_, loop_.stats(), totals_));
}

// mae.png and, from telemetry.csv's first and last trial, the joints and the end-effector path.
void TaskRun::plot() {
  if (!gnuplot_available()) {
    std::fprintf(stderr, "purkinje: warning: gnuplot not found (Debian: gnuplot-nox); plots skipped\n");
    return;
  }
  std::vector<TrialTrace> traces;
  if (in_.options.telemetry != TelemetryMode::kNone && totals_.telemetry_rows > 0) {
    std::vector<std::uint64_t> wanted = {0};
    if (totals_.trials_completed > 1) wanted.push_back(totals_.trials_completed - 1);
    traces = read_telemetry_traces((fs::path(out_dir_) / "telemetry.csv").string(), wanted,
                                   in_.task.samples_per_trial, in_.task.sample_period_s, short_names_);
  }
  std::string warning;
  make_plots(out_dir_, traces, hw_.fk, short_names_, warning);
  if (!warning.empty()) std::fprintf(stderr, "purkinje: warning: %s\n", warning.c_str());
}

}  // namespace purkinje::app
