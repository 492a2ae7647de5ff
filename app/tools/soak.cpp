#include "tools/soak.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "config/config_paths.hpp"
#include "config/task_config.hpp"
#include "run/checkpoint.hpp"
#include "run/json_writer.hpp"
#include "run/run_summary.hpp"
#include "run/run_task.hpp"
#include "tools/process_memory.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr double kProgressEveryS = 60.0;
// Lockstep runs the arm and the full network at a few times real time at most: the trial
// budget only bounds what the run sizes up front, the clock ends the soak.
constexpr double kMaxRealTimeFactor = 50.0;
constexpr std::uint64_t kSoakCheckpointEveryTrials = 25;

struct RssSample {
  double elapsed_s = 0.0;
  std::uint64_t trials = 0;
  double rss_mib = 0.0;
  double peak_rss_mib = 0.0;
};

RssSample sample_rss() {
  const ProcessMemory m = process_memory();
  RssSample s;
  s.rss_mib = m.resident_mib;
  s.peak_rss_mib = m.peak_mib;
  return s;
}

// The cycle: payload, band, push (the paper's unstructured tests, values of config/README.md),
// then the position baseline in charge, then the cerebellum again.
void add_cycle(TaskConfig& task, std::uint64_t first) {
  const auto add = [&](std::uint64_t from, std::uint64_t to, auto what) {
    ScheduledPerturbation p;
    p.trials = {first + from, first + to};
    p.what = what;
    p.origin = "soak cycle at trial " + std::to_string(first);
    task.perturbations.push_back(p);
  };
  add(5, 7, sim::Payload{0.5, 0.3});
  add(12, 14, sim::ElasticBand{{0.6, -0.2, -0.3}, 50.0, 0.1});
  add(19, 19, sim::Push{{10.0, 0.0, 0.0}, 0.5, 0.2});
  task.switches.push_back({first + 28, "position", "soak cycle at trial " + std::to_string(first)});
  task.switches.push_back({first + 33, "cerebellar", "soak cycle at trial " + std::to_string(first)});
}

class SoakHooks final : public RunHooks {
 public:
  SoakHooks(const SoakOptions& options, std::string out_dir)
      : options_(options), out_dir_(std::move(out_dir)), start_(std::chrono::steady_clock::now()) {}

  void adjust_task(TaskConfig& task) override {
    const double trial_s = task.sample_period_s * static_cast<double>(task.samples_per_trial);
    const double budget = options_.minutes * 60.0 / trial_s * (options_.realtime ? 1.0 : kMaxRealTimeFactor);
    task.trials = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(budget)) + 1);
    task.controller = "cerebellar";
    task.perturbations.clear();
    task.switches.clear();
    for (std::uint64_t first = 0; first < task.trials; first += kSoakCycleTrials) add_cycle(task, first);
    task.checkpoint_every_trials = kSoakCheckpointEveryTrials;
    csv_.open((fs::path(out_dir_) / "soak.csv").string());
    csv_ << "elapsed_s,trials,rss_mib,peak_rss_mib\n" << std::flush;
    record(0);
  }

  bool after_trial(std::uint64_t trials_done, const RunTotals&) override {
    const RssSample& s = record(trials_done);
    if (s.elapsed_s - last_progress_s_ >= kProgressEveryS) {
      last_progress_s_ = s.elapsed_s;
      std::fprintf(stderr, "soak: %.1f/%.0f min, %llu trials, RSS %.1f MiB (peak %.1f MiB)\n", s.elapsed_s / 60.0,
                   options_.minutes, static_cast<unsigned long long>(trials_done), s.rss_mib, s.peak_rss_mib);
    }
    return s.elapsed_s < options_.minutes * 60.0;
  }

  void finished(const RunTotals& totals) override {
    record(totals.trials_completed);
    // Sample 0 is before the network was sized: the soak's memory starts after the first trial.
    const std::size_t first = samples_.size() > 2 ? 1 : 0;
    std::vector<double> t, rss;
    for (std::size_t i = first; i < samples_.size(); ++i) {
      const RssSample& s = samples_[i];
      t.push_back(s.elapsed_s / 3600.0);
      rss.push_back(s.rss_mib);
    }
    // The slope after the first tenth: configure-time allocation and page faults come first.
    const std::size_t settled = samples_.size() / 10;
    const double slope_all = least_squares_slope(t.data(), rss.data(), t.size());
    const double slope_settled = least_squares_slope(t.data() + settled, rss.data() + settled, t.size() - settled);
    double max_rss = 0.0;
    for (double r : rss) max_rss = std::max(max_rss, r);
    std::uint64_t swaps = 0;
    for (const RunFault& e : totals.events) swaps += e.kind == "switched" ? 1 : 0;
    const auto faults = static_cast<std::uint64_t>(totals.faults.size());

    JsonWriter j;
    j.begin_object().field("minutes_requested", options_.minutes).field("wall_time_s", samples_.back().elapsed_s);
    j.field("clock", totals.clock).field("trials", totals.trials_completed).field("samples", std::uint64_t{samples_.size()});
    j.field("rss_before_run_mib", samples_.front().rss_mib).field("rss_first_mib", rss.front());
    j.field("rss_last_mib", samples_.back().rss_mib).field("rss_max_mib", max_rss);
    j.field("peak_rss_mib", samples_.back().peak_rss_mib);
    j.field("rss_slope_mib_per_hour", slope_all).field("rss_slope_after_first_tenth_mib_per_hour", slope_settled);
    j.field("overruns", totals.overruns).field("faults", faults).field("swaps", swaps);
    j.field("checkpoints_written", totals.checkpoints_written).field("telemetry_dropped", totals.telemetry_dropped);
    j.field("error", totals.error).end_object();
    write_file_atomically((fs::path(out_dir_) / "soak_report.json").string(), j.str() + "\n");
    std::fprintf(stderr,
                 "soak: %.1f min, %llu trials (%s); RSS first %.1f, last %.1f, max %.1f MiB, slope %.2f MiB/h "
                 "(%.2f after the first tenth); overruns %llu, faults %llu, swaps %llu, checkpoints %llu; %s\n",
                 samples_.back().elapsed_s / 60.0, static_cast<unsigned long long>(totals.trials_completed),
                 totals.clock.c_str(), rss.front(), rss.back(), max_rss, slope_all,
                 slope_settled, static_cast<unsigned long long>(totals.overruns),
                 static_cast<unsigned long long>(faults), static_cast<unsigned long long>(swaps),
                 static_cast<unsigned long long>(totals.checkpoints_written),
                 (fs::path(out_dir_) / "soak_report.json").c_str());
  }

 private:
  const RssSample& record(std::uint64_t trials) {
    RssSample s = sample_rss();
    s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    s.trials = trials;
    samples_.push_back(s);
    char row[128];
    std::snprintf(row, sizeof row, "%.3f,%llu,%.3f,%.3f\n", s.elapsed_s, static_cast<unsigned long long>(trials),
                  s.rss_mib, s.peak_rss_mib);
    csv_ << row << std::flush;
    return samples_.back();
  }

  SoakOptions options_;
  std::string out_dir_;
  std::chrono::steady_clock::time_point start_;
  std::ofstream csv_;
  std::vector<RssSample> samples_;
  double last_progress_s_ = 0.0;
};

}  // namespace

double least_squares_slope(const double* x, const double* y, std::size_t n) {
  if (n < 2) return 0.0;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

int soak(const SoakOptions& options) {
  const std::string out_dir = options.out_dir.empty() ? "runs/soak-" + timestamp() : options.out_dir;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "purkinje: %s: cannot create the output folder: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  SoakHooks hooks(options, out_dir);
  RunOptions run;
  run.task_path = options.task_file.empty() ? default_task_file() : options.task_file;
  run.controller = "cerebellar";
  run.out_dir = out_dir;
  run.telemetry = TelemetryMode::kNone;
  run.realtime = options.realtime;
  run.hooks = &hooks;
  std::fprintf(stderr, "soak: %g min of %s on the simulated arm, %s; a cycle of %llu trials: payload, elastic band, "
               "push, position baseline, cerebellum; RSS in %s/soak.csv\n",
               options.minutes, run.task_path.c_str(), options.realtime ? "wall clock 500 Hz" : "lockstep",
               static_cast<unsigned long long>(kSoakCycleTrials), out_dir.c_str());
  return run_task(run);
}

}  // namespace purkinje::app
