// purkinje: run the paper's tasks on the simulated arm, or a robot over DDS, with a controller plugin.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "experiment_command.hpp"
#include "run_command.hpp"
#include "soak_command.hpp"
#ifdef PURKINJE_WITH_SIM
#include "bench_loop.hpp"
#include "identify_dynamics_command.hpp"
#include "sim_commands.hpp"
#include "sim_robot.hpp"
#endif

int main(int argc, char** argv) {
  using namespace purkinje::app;
  CLI::App app{"purkinje: a plugin-based torque controller for compliant arms (Abadia et al.'s cerebellum)"};
  app.require_subcommand(1);

  app.add_subcommand("plugins", "List the controller plugins in the search path ($PURKINJE_PLUGIN_PATH first)");

  RunOptions run;
  std::string telemetry = "first-last";
  std::uint64_t trials = 0, seed = 0;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a task's trials; writes trials.csv, summary.json, plots");
  CLI::Option* task_opt = run_cmd->add_option("task", run.task_path, "Task file (config/tasks/*.yaml)")->check(CLI::ExistingFile);
  run_cmd->add_option("--resume", run.resume_dir, "Continue the run in this --out folder from its last checkpoint")
      ->excludes(task_opt);
  run_cmd->add_option("--controller", run.controller, "Controller plugin name or .so path (default: the task's)");
  CLI::Option* trials_opt = run_cmd->add_option("--trials", trials, "Number of trials (default: the task's)")
                                ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000}));
  run_cmd->add_option("--out", run.out_dir, "Output folder (default: runs/<task>-<controller>-<timestamp>)");
  CLI::Option* seed_opt = run_cmd->add_option("--seed", seed, "Seed (default: the task's)");
  run_cmd->add_option("--telemetry", telemetry, "Which trials go to telemetry.csv: first-last, all, none or a list 0,249,499")
      ->check(CLI::IsMember({"first-last", "all", "none"}) | CLI::Validator(
          [](const std::string& s) { return parse_trial_list(s) ? std::string() : "expected first-last, all, none or trial numbers 0,249,499"; },
          "LIST"));
  run_cmd->add_flag("--realtime", run.realtime, "Wall-clock 500 Hz with SCHED_FIFO instead of lockstep (as fast as possible)");
  run_cmd->add_option("--hal", run.hal, "sim: the Simbody arm in this process; dds: a robot (or sim-robot) over DDS, wall clock")
      ->check(CLI::IsMember({"sim", "dds"}));
  run.dds_file = default_dds_file();
  run_cmd->add_option("--dds-config", run.dds_file, "DDS configuration for --hal dds (config/dds/*.yaml)")
      ->check(CLI::ExistingFile);

  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  bool bench_json = false;
  CLI::App* bench_dds_cmd = bench->add_subcommand("dds", "State -> command round trip over DDS (p50/p99/max)");
  std::size_t dds_samples = 2000;
  bool dds_one_process = false;
  std::string bench_dds_file = default_dds_file();
  bench_dds_cmd->add_option("--samples", dds_samples, "States sent at 500 Hz")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10'000'000}));
  bench_dds_cmd->add_option("--dds-config", bench_dds_file, "DDS configuration (domain, QoS, Cyclone config)")
      ->check(CLI::ExistingFile);
  bench_dds_cmd->add_flag("--one-process", dds_one_process, "Both sides in this process (Cyclone delivers locally)");
  bench_dds_cmd->add_flag("--json", bench_json, "Print JSON");

  CLI::App* bench_cerebellum_cmd =
      bench->add_subcommand("cerebellum", "Cost per tick of the cerebellar controller alone (no arm), fed the circle");
  BenchCerebellumOptions cerebellum_bench;
  bench_cerebellum_cmd->add_option("--seconds", cerebellum_bench.seconds, "Simulated seconds")->check(CLI::Range(0.01, 3600.0));
  bench_cerebellum_cmd->add_flag("--callgrind", cerebellum_bench.callgrind,
                                 "Instructions per update() under valgrind's callgrind (machine load does not move it)");
  bench_cerebellum_cmd->add_option("--worst-bursts", cerebellum_bench.worst_bursts,
                                   "Worst-case ticks: CF bursts in every micro-complex at once, 100 steps apart")
      ->check(CLI::Range(std::size_t{0}, std::size_t{1000}));
  bench_cerebellum_cmd->add_option("--engine", cerebellum_bench.engine, "Network engine")
      ->check(CLI::IsMember({"fast", "reference"}));
  bench_cerebellum_cmd->add_flag("--json", bench_json, "Print JSON");

  ExperimentOptions experiment;
  CLI::App* experiment_cmd = app.add_subcommand("experiment", "Reproduce a paper's experiments");
  experiment_cmd->require_subcommand(1);
  CLI::App* paper_cmd = experiment_cmd->add_subcommand(
      "paper", "Abadia et al. Sec. III on the simulated arm, both controllers; writes RESULTS.md and results/*.png");
  paper_cmd->add_option("--out", experiment.out_dir, "Output folder (default: runs/paper-<timestamp>)");
  paper_cmd->add_flag("--quick", experiment.quick, "A short version (few trials, a reduced network), for CI");
  paper_cmd->add_option("--jobs", experiment.jobs, "Stages run in parallel (child processes)")->check(CLI::Range(1, 64));
  paper_cmd->add_flag("--report-only", experiment.report_only, "Only rewrite RESULTS.md from the stages already in --out");
  paper_cmd->add_flag("--resume", experiment.resume, "Keep the stages --out records as done; run the others");

  SoakOptions soak_options;
  CLI::App* soak_cmd = app.add_subcommand(
      "soak", "The arm and the cerebellum for M minutes with perturbations, swaps and checkpoints; RSS over time");
  soak_cmd->add_option("--minutes", soak_options.minutes, "Wall-clock minutes")->check(CLI::Range(0.01, 10'000.0));
  soak_cmd->add_option("--out", soak_options.out_dir, "Output folder (default: runs/soak-<timestamp>)");
  soak_cmd->add_option("--task", soak_options.task_file, "Task file (default: config/tasks/circle.yaml)")
      ->check(CLI::ExistingFile);
  soak_cmd->add_flag("--realtime", soak_options.realtime, "Wall-clock 500 Hz with SCHED_FIFO instead of lockstep");

  std::string ctl_run;
  std::vector<std::string> ctl_words;
  CLI::App* ctl = app.add_subcommand("ctl", "Command a running `purkinje run`: status, stop, estop, switch NAME, load PATH");
  ctl->add_option("--run", ctl_run, "The run's --out folder (it holds control.sock)")->required();
  ctl->add_option("request", ctl_words, "status | stop | estop | switch NAME | load PATH")->required();

  // Without the simulator these sub-commands are not registered (PURKINJE_BUILD_SIM=OFF).
#ifdef PURKINJE_WITH_SIM
  SimRobotOptions robot;
  robot.dds_file = default_dds_file();
  robot.arm_file = default_arm_file();
  CLI::App* robot_cmd = app.add_subcommand(
      "sim-robot", "Serve the simulated arm over DDS as a robot: JointState out, JointCommand in, wall clock");
  robot_cmd->add_option("--config", robot.dds_file, "DDS configuration (config/dds/*.yaml)")->check(CLI::ExistingFile);
  robot_cmd->add_option("--arm", robot.arm_file, "Arm configuration")->check(CLI::ExistingFile);
  robot_cmd->add_option("--seconds", robot.seconds, "Stop after this long (default: until Ctrl-C / SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  robot_cmd->add_flag("--realtime", robot.realtime, "SCHED_FIFO and locked memory for the stepping loop");

  CLI::App* bench_sim_cmd = bench->add_subcommand("sim", "Real-time factor of the simulated arm alone");
  double bench_seconds = 2.0;
  int bench_runs = 3;
  std::string bench_arm = default_arm_file();
  bench_sim_cmd->add_option("--seconds", bench_seconds, "Simulated seconds per run")->check(CLI::Range(0.01, 3600.0));
  bench_sim_cmd->add_option("--runs", bench_runs, "Runs per mode (the median is reported)")->check(CLI::Range(1, 99));
  bench_sim_cmd->add_option("--arm", bench_arm, "Arm configuration")->check(CLI::ExistingFile);
  bench_sim_cmd->add_flag("--json", bench_json, "Print JSON");

  BenchLoopOptions loop_bench;
  CLI::App* bench_loop_cmd =
      bench->add_subcommand("loop", "Arm + cerebellar controller in the lockstep loop on the circle: cost per tick, split");
  bench_loop_cmd->add_option("--seconds", loop_bench.seconds, "Simulated seconds")->check(CLI::Range(0.01, 3600.0));
  bench_loop_cmd->add_option("--task", loop_bench.task_file, "Task file (default: config/tasks/circle.yaml)")
      ->check(CLI::ExistingFile);
  bench_loop_cmd->add_flag("--json", loop_bench.json, "Print JSON");
  bench_loop_cmd->add_option("--pipeline", loop_bench.pipeline, "The network on a second core: auto, always or never (default: the task's)")
      ->check(CLI::IsMember({"auto", "always", "never"}));

  std::vector<std::string> recordings;
  bool validate_json = false, no_assist_spring = false;
  std::string urdf = default_urdf_file();
  CLI::App* validate = app.add_subcommand(
      "validate-dynamics", "Compare the arm model's inverse dynamics with torques recorded on the real arm");
  validate->add_option("files", recordings, "Recording CSV files")->required()->check(CLI::ExistingFile);
  validate->add_flag("--json", validate_json, "Print JSON");
  validate->add_flag("--no-assist-spring", no_assist_spring, "Leave out the S1 assist spring");
  validate->add_option("--urdf", urdf, "URDF of the arm")->check(CLI::ExistingFile);

  IdentifyDynamicsOptions identify;
  identify.arm_file = default_arm_file();
  std::size_t holdout = 0;
  CLI::App* identify_cmd = app.add_subcommand(
      "identify-dynamics", "Identify the arm's inertia and joint friction from recordings; score them on held-out files");
  identify_cmd->add_option("files", identify.files, "Recording CSV files")->required()->check(CLI::ExistingFile);
  identify_cmd->add_option("--arm", identify.arm_file, "Arm configuration (URDF, joints, assist spring)")
      ->check(CLI::ExistingFile);
  identify_cmd->add_option("--out", identify.out_file, "Parameter file to write (an arm's `dynamics:` names it)");
  CLI::Option* holdout_opt =
      identify_cmd->add_option("--holdout", holdout, "Files held out of the fit and scored (default: a quarter)")
          ->check(CLI::Range(std::size_t{0}, std::size_t{100000}));
  identify_cmd->add_option("--test", identify.test_files, "Files scored only, never fitted (instead of --holdout)")
      ->check(CLI::ExistingFile);
  identify_cmd->add_flag("--json", identify.json, "Print JSON");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "purkinje: %s (see purkinje --help)\n", what.c_str());
    return 2;
  }

  if (app.got_subcommand("plugins")) return list_plugins();
  if (run_cmd->parsed()) {
    for (const char* own : {"--controller", "--trials", "--seed", "--out", "--telemetry", "--realtime", "--hal", "--dds-config"})
      if (!run.resume_dir.empty() && run_cmd->count(own) > 0) {
        std::fprintf(stderr, "purkinje: run: --resume continues the run as it was started (its run-record.txt); "
                     "expected no %s\n", own);
        return 2;
      }
    if (run.resume_dir.empty() && run.task_path.empty()) {
      std::fprintf(stderr, "purkinje: run: expected a task file (config/tasks/*.yaml) or --resume DIR (see purkinje run --help)\n");
      return 2;
    }
    if (*trials_opt) run.trials = trials;
    if (*seed_opt) run.seed = seed;
    run.telemetry = telemetry == "all" ? TelemetryMode::kAll
                    : telemetry == "none" ? TelemetryMode::kNone
                                          : TelemetryMode::kFirstLast;
    if (const auto list = parse_trial_list(telemetry)) run.telemetry_trials = *list;
    return run_task(run);
  }
  if (bench_dds_cmd->parsed()) return bench_dds(bench_dds_file, dds_samples, dds_one_process, bench_json);
  if (bench_cerebellum_cmd->parsed()) {
    cerebellum_bench.json = bench_json;
    return bench_cerebellum(cerebellum_bench);
  }
  if (ctl->parsed()) return control_run(ctl_run, ctl_words);
  if (soak_cmd->parsed()) return soak(soak_options);
  if (paper_cmd->parsed()) return experiment_paper(experiment);
#ifdef PURKINJE_WITH_SIM
  if (robot_cmd->parsed()) return sim_robot(robot);
  if (bench_sim_cmd->parsed()) return bench_sim(bench_arm, bench_seconds, bench_runs, bench_json);
  if (bench_loop_cmd->parsed()) return bench_loop(loop_bench);
  if (validate->parsed()) return validate_dynamics(recordings, urdf, !no_assist_spring, validate_json);
  if (identify_cmd->parsed()) {
    if (*holdout_opt) identify.holdout = holdout;
    return identify_dynamics(identify);
  }
#endif
  return 2;
}
