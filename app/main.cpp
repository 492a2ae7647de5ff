// purkinje: run the paper's tasks on the simulated arm, or a robot over DDS, with a controller
// plugin. The command line only: each room registers its sub-commands.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "experiment/experiment_command.hpp"
#ifdef PURKINJE_WITH_SIM
#include "arm/arm_cli.hpp"
#endif
#include "run/run_cli.hpp"
#include "tools/tools_cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"purkinje: a plugin-based torque controller for compliant arms (Abadia et al.'s cerebellum)"};
  app.require_subcommand(1);
  purkinje::app::add_run_commands(app);
  purkinje::app::add_experiment_commands(app);
  purkinje::app::add_tools_commands(app);
#ifdef PURKINJE_WITH_SIM
  purkinje::app::add_arm_commands(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {  // a sub-command's exit code (exit_code.hpp)
    return e.get_exit_code();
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
  return 0;
}
