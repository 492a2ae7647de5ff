#include "run/run_cli.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "config/config_paths.hpp"
#include "config/exit_code.hpp"
#include "config/task_config.hpp"
#include "config/yaml_reader.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

namespace {

// What the command line gives beside RunOptions, before it is checked and resolved.
struct RunCommandLine {
  RunOptions run;
  std::string telemetry = "first-last";
  std::uint64_t trials = 0;
  std::string seed;  // text: CLI11 would wrap -1 to 2^64 - 1
  CLI::App* command = nullptr;
  CLI::Option* trials_option = nullptr;
  CLI::Option* seed_option = nullptr;
};

// --resume takes none of the options that start a run; a run needs a task or --resume.
int check_and_run(RunCommandLine& c) {
  for (const char* own : {"--controller", "--trials", "--seed", "--out", "--replace", "--telemetry", "--realtime", "--hal",
                           "--dds-config"})
    if (!c.run.resume_dir.empty() && c.command->count(own) > 0)
      return report_error(ConfigError(std::string("--resume continues the run as it was started (its run-record.txt); "
                                                  "expected no ") + own), "run: ");
  if (c.run.resume_dir.empty() && c.run.task_path.empty())
    return report_error(ConfigError("expected a task file (config/tasks/*.yaml) or --resume DIR (see purkinje run --help)"),
                        "run: ");
  if (*c.trials_option) c.run.trials = c.trials;
  if (*c.seed_option) {
    const std::optional<std::int64_t> seed = parse_integer_text(c.seed);
    if (!seed || *seed < 0 || *seed > kMaxSeed)
      return report_error(ConfigError("--seed: expected an integer in [0, " + std::to_string(kMaxSeed) +
                                      "] written in digits, got '" + c.seed + "'"), "run: ");
    c.run.seed = static_cast<std::uint64_t>(*seed);
  }
  c.run.telemetry = c.telemetry == "all"    ? TelemetryMode::kAll
                    : c.telemetry == "none" ? TelemetryMode::kNone
                                            : TelemetryMode::kFirstLast;
  if (const auto list = parse_trial_list(c.telemetry)) c.run.telemetry_trials = *list;
  return run_task(c.run);
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto c = std::make_shared<RunCommandLine>();
  RunOptions& run = c->run;
  CLI::App* cmd = app.add_subcommand("run", "Run a task's trials; writes trials.csv, summary.json, plots");
  c->command = cmd;
  CLI::Option* task = cmd->add_option("task", run.task_path, "Task file (config/tasks/*.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--resume", run.resume_dir, "Continue the run in this --out folder from its last checkpoint")
      ->excludes(task);
  cmd->add_option("--controller", run.controller, "Controller plugin name or .so path (default: the task's)");
  c->trials_option = cmd->add_option("--trials", c->trials, "Number of trials (default: the task's)")
                         ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000}));
  cmd->add_option("--out", run.out_dir, "Output folder (default: runs/<task>-<controller>-<timestamp>)");
  cmd->add_flag("--replace", run.replace, "Delete the outputs an earlier run left in --out (else such a folder is refused)");
  c->seed_option = cmd->add_option("--seed", c->seed, "Seed (default: the task's)");
  cmd->add_option("--telemetry", c->telemetry, "Which trials go to telemetry.csv: first-last, all, none or a list 0,249,499")
      ->check(CLI::IsMember({"first-last", "all", "none"}) | CLI::Validator(
          [](const std::string& s) { return parse_trial_list(s) ? std::string() : "expected first-last, all, none or trial numbers 0,249,499"; },
          "LIST"));
  cmd->add_flag("--realtime", run.realtime, "Wall-clock 500 Hz with SCHED_FIFO instead of lockstep (as fast as possible)");
  cmd->add_option("--hal", run.hal, "sim: the Simbody arm in this process; dds: a robot (or sim-robot) over DDS, wall clock")
      ->check(CLI::IsMember({"sim", "dds"}));
  run.dds_file = default_dds_file();
  cmd->add_option("--dds-config", run.dds_file, "DDS configuration for --hal dds (config/dds/*.yaml)")
      ->check(CLI::ExistingFile);
  cmd->callback([c] { exit_with(check_and_run(*c)); });
}

}  // namespace purkinje::app
