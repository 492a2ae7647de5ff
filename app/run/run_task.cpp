#include "run/run_task.hpp"

#include <cstdio>
#include <ctime>

#include "config/exit_code.hpp"
#include "run/run_hardware.hpp"
#include "run/run_input.hpp"
#include "run/task_run.hpp"

namespace purkinje::app {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

int run_task(const RunOptions& options) {
  try {
    std::string error;
    int code = kExitOk;
    {
      RunInput input = read_run_input(options);
      RunHardware hardware = open_hardware(input);
      TaskRun run(std::move(input), hardware);
      run.open_outputs();
      run.run_trials();
      run.finish();
      error = run.totals().error;
      code = run.exit_code();
    }  // the loop, its controllers and the arm are gone before the last line
    if (!error.empty()) std::fprintf(stderr, "purkinje: run: %s\n", error.c_str());
    return code;
  } catch (const std::exception& e) {
    return report_error(e);
  }
}

}  // namespace purkinje::app
