#include "tools/tools_cli.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "config/config_paths.hpp"
#include "config/exit_code.hpp"
#include "tools/commands.hpp"
#include "tools/soak.hpp"
#ifdef PURKINJE_WITH_SIM
#include "tools/bench_loop.hpp"
#include "tools/identify_dynamics.hpp"
#include "tools/sim_commands.hpp"
#include "tools/sim_robot.hpp"
#endif

namespace purkinje::app {

namespace {

void add_bench_dds(CLI::App& bench) {
  struct Options {
    std::size_t samples = 2000;
    bool one_process = false;
    bool json = false;
    std::string dds_file = default_dds_file();
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand("dds", "State -> command round trip over DDS (p50/p99/max)");
  cmd->add_option("--samples", o->samples, "States sent at 500 Hz")->check(CLI::Range(std::size_t{1}, std::size_t{10'000'000}));
  cmd->add_option("--dds-config", o->dds_file, "DDS configuration (domain, QoS, Cyclone config)")->check(CLI::ExistingFile);
  cmd->add_flag("--one-process", o->one_process, "Both sides in this process (Cyclone delivers locally)");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { exit_with(bench_dds(o->dds_file, o->samples, o->one_process, o->json)); });
}

void add_bench_cerebellum(CLI::App& bench) {
  auto o = std::make_shared<BenchCerebellumOptions>();
  CLI::App* cmd = bench.add_subcommand("cerebellum", "Cost per tick of the cerebellar controller alone (no arm), fed the circle");
  cmd->add_option("--seconds", o->seconds, "Simulated seconds")->check(CLI::Range(0.01, 3600.0));
  cmd->add_flag("--callgrind", o->callgrind, "Instructions per update() under valgrind's callgrind (machine load does not move it)");
  cmd->add_option("--worst-bursts", o->worst_bursts, "Worst-case ticks: CF bursts in every micro-complex at once, 100 steps apart")
      ->check(CLI::Range(std::size_t{0}, std::size_t{1000}));
  cmd->add_option("--engine", o->engine, "Network engine")->check(CLI::IsMember({"fast", "reference"}));
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { exit_with(bench_cerebellum(*o)); });
}

void add_soak(CLI::App& app) {
  auto o = std::make_shared<SoakOptions>();
  CLI::App* cmd = app.add_subcommand(
      "soak", "The arm and the cerebellum for M minutes with perturbations, swaps and checkpoints; RSS over time");
  cmd->add_option("--minutes", o->minutes, "Wall-clock minutes")->check(CLI::Range(0.01, 10'000.0));
  cmd->add_option("--out", o->out_dir, "Output folder (default: runs/soak-<timestamp>)");
  cmd->add_option("--task", o->task_file, "Task file (default: config/tasks/circle.yaml)")->check(CLI::ExistingFile);
  cmd->add_flag("--realtime", o->realtime, "Wall-clock 500 Hz with SCHED_FIFO instead of lockstep");
  cmd->callback([o] { exit_with(soak(*o)); });
}

void add_ctl(CLI::App& app) {
  struct Options {
    std::string run;
    std::vector<std::string> words;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("ctl", "Command a running `purkinje run`: status, stop, estop, switch NAME, load PATH");
  cmd->add_option("--run", o->run, "The run's --out folder (it holds control.sock)")->required();
  cmd->add_option("request", o->words, "status | stop | estop | switch NAME | load PATH")->required();
  cmd->callback([o] { exit_with(control_run(o->run, o->words)); });
}

#ifdef PURKINJE_WITH_SIM
void add_sim_robot(CLI::App& app) {
  auto o = std::make_shared<SimRobotOptions>();
  o->dds_file = default_dds_file();
  o->arm_file = default_arm_file();
  CLI::App* cmd = app.add_subcommand(
      "sim-robot", "Serve the simulated arm over DDS as a robot: JointState out, JointCommand in, wall clock");
  cmd->add_option("--config", o->dds_file, "DDS configuration (config/dds/*.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--arm", o->arm_file, "Arm configuration")->check(CLI::ExistingFile);
  cmd->add_option("--seconds", o->seconds, "Stop after this long (default: until Ctrl-C / SIGTERM)")->check(CLI::Range(0.0, 1e6));
  cmd->add_flag("--realtime", o->realtime, "SCHED_FIFO and locked memory for the stepping loop");
  cmd->callback([o] { exit_with(sim_robot(*o)); });
}

void add_bench_sim(CLI::App& bench) {
  struct Options {
    double seconds = 2.0;
    int runs = 3;
    std::string arm = default_arm_file();
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand("sim", "Real-time factor of the simulated arm alone");
  cmd->add_option("--seconds", o->seconds, "Simulated seconds per run")->check(CLI::Range(0.01, 3600.0));
  cmd->add_option("--runs", o->runs, "Runs per mode (the median is reported)")->check(CLI::Range(1, 99));
  cmd->add_option("--arm", o->arm, "Arm configuration")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { exit_with(bench_sim(o->arm, o->seconds, o->runs, o->json)); });
}

void add_bench_loop(CLI::App& bench) {
  auto o = std::make_shared<BenchLoopOptions>();
  CLI::App* cmd =
      bench.add_subcommand("loop", "Arm + cerebellar controller in the lockstep loop on the circle: cost per tick, split");
  cmd->add_option("--seconds", o->seconds, "Simulated seconds")->check(CLI::Range(0.01, 3600.0));
  cmd->add_option("--task", o->task_file, "Task file (default: config/tasks/circle.yaml)")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_option("--pipeline", o->pipeline, "The network on a second core: auto, always or never (default: the task's)")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  cmd->callback([o] { exit_with(bench_loop(*o)); });
}

void add_validate_dynamics(CLI::App& app) {
  struct Options {
    std::vector<std::string> recordings;
    bool json = false, no_assist_spring = false;
    std::string urdf = default_urdf_file();
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "validate-dynamics", "Compare the arm model's inverse dynamics with torques recorded on the real arm");
  cmd->add_option("files", o->recordings, "Recording CSV files")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--no-assist-spring", o->no_assist_spring, "Leave out the S1 assist spring");
  cmd->add_option("--urdf", o->urdf, "URDF of the arm")->check(CLI::ExistingFile);
  cmd->callback([o] { exit_with(validate_dynamics(o->recordings, o->urdf, !o->no_assist_spring, o->json)); });
}

void add_identify_dynamics(CLI::App& app) {
  auto o = std::make_shared<IdentifyDynamicsOptions>();
  o->arm_file = default_arm_file();
  auto holdout = std::make_shared<std::size_t>(0);
  CLI::App* cmd = app.add_subcommand(
      "identify-dynamics", "Identify the arm's inertia and joint friction from recordings; score them on held-out files");
  cmd->add_option("files", o->files, "Recording CSV files")->required()->check(CLI::ExistingFile);
  cmd->add_option("--arm", o->arm_file, "Arm configuration (URDF, joints, assist spring)")->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out_file, "Parameter file to write (an arm's `dynamics:` names it)");
  CLI::Option* holdout_opt =
      cmd->add_option("--holdout", *holdout, "Files held out of the fit and scored (default: a quarter)")
          ->check(CLI::Range(std::size_t{0}, std::size_t{100000}));
  cmd->add_option("--test", o->test_files, "Files scored only, never fitted (instead of --holdout)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o, holdout, holdout_opt] {
    if (*holdout_opt) o->holdout = *holdout;
    exit_with(identify_dynamics(*o));
  });
}
#endif

}  // namespace

void add_tools_commands(CLI::App& app) {
  app.add_subcommand("plugins", "List the controller plugins in the search path ($PURKINJE_PLUGIN_PATH first)")
      ->callback([] { exit_with(list_plugins()); });
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  add_bench_dds(*bench);
  add_bench_cerebellum(*bench);
  add_soak(app);
  add_ctl(app);
  // Without the simulator these sub-commands are not registered (PURKINJE_BUILD_SIM=OFF).
#ifdef PURKINJE_WITH_SIM
  add_sim_robot(app);
  add_bench_sim(*bench);
  add_bench_loop(*bench);
  add_validate_dynamics(app);
  add_identify_dynamics(app);
#endif
}

}  // namespace purkinje::app
