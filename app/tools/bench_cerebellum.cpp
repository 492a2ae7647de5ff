// `purkinje bench cerebellum`: the cerebellar controller's cost per tick, without the arm.
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "config/exit_code.hpp"
#include "purkinje/types/error.hpp"
#include "tools/cerebellum_bench.hpp"
#include "tools/commands.hpp"

namespace purkinje::app {

namespace {

// The same bench again under callgrind, without the worst-case bursts: every update() it
// makes is one of the counted ticks.
int print_instruction_count(double seconds, const std::string& engine, bool json) {
  char exe[PATH_MAX] = {};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw ResourceError("cannot find /proc/self/exe");
  char seconds_text[32];
  std::snprintf(seconds_text, sizeof seconds_text, "%.17g", seconds);
  const auto ticks = static_cast<std::size_t>(std::lround(seconds / 0.002));
  const cerebellar::InstructionCount n = cerebellar::count_update_instructions(
      {exe, "bench", "cerebellum", "--seconds", seconds_text, "--engine", engine, "--worst-bursts", "0"}, ticks);
  if (json)
    std::printf("{\"engine\": \"%s\", \"instructions_per_tick\": %.0f, \"ticks\": %zu, \"instructions\": %llu}\n",
                engine.c_str(), n.per_tick, n.ticks, static_cast<unsigned long long>(n.instructions));
  else
    std::printf("%s engine: %.0f instructions per tick in CerebellarController::update() (callgrind, %zu ticks)\n",
                engine.c_str(), n.per_tick, n.ticks);
  return 0;
}

}  // namespace

int bench_cerebellum(const BenchCerebellumOptions& o) {
  cerebellar::CerebellumBenchOptions options;
  options.seconds = o.seconds;
  options.engine = o.engine == "reference" ? cerebellar::EngineKind::kReference : cerebellar::EngineKind::kFast;
  options.worst_case_bursts = o.worst_bursts;
  try {
    if (o.callgrind) return print_instruction_count(o.seconds, o.engine, o.json);
    const cerebellar::CerebellumBenchResult r = cerebellar::run_cerebellum_bench(options);
    std::fputs((o.json ? cerebellar::to_json(r) + "\n" : cerebellar::to_text(r)).c_str(), stdout);
  } catch (const std::exception& e) {
    return report_error(e, "bench cerebellum: ");
  }
  return 0;
}

}  // namespace purkinje::app
