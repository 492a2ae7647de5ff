// Stand-alone `purkinje bench cerebellum`:
//   bench_cerebellum [seconds] [fast|reference] [--json] [--lag=S] [--worst=N] [--callgrind]
// --callgrind runs this bench again under valgrind and prints the instructions per update().
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "purkinje/types/error.hpp"
#include "config/exit_code.hpp"
#include "tools/cerebellum_bench.hpp"

int main(int argc, char** argv) {
  using namespace purkinje::cerebellar;
  CerebellumBenchOptions o;
  bool json = false, callgrind = false;
  std::vector<std::string> passed_on;  // the options the run under valgrind repeats
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--callgrind") == 0) callgrind = true;
    else if (std::strcmp(argv[i], "reference") == 0) o.engine = EngineKind::kReference;
    else if (std::strcmp(argv[i], "fast") == 0) o.engine = EngineKind::kFast;
    else if (std::strncmp(argv[i], "--lag=", 6) == 0) o.lag_s = std::atof(argv[i] + 6);
    else if (std::strncmp(argv[i], "--worst=", 8) == 0) o.worst_case_bursts = std::strtoul(argv[i] + 8, nullptr, 10);
    else if (char* end = nullptr; (o.seconds = std::strtod(argv[i], &end)) <= 0.0 || *end != '\0') {
      std::fprintf(stderr, "bench_cerebellum: %s: expected seconds > 0, fast, reference or an option\n", argv[i]);
      return 2;
    }
    if (std::strcmp(argv[i], "--callgrind") != 0 && std::strcmp(argv[i], "--json") != 0 &&
        std::strncmp(argv[i], "--worst=", 8) != 0)
      passed_on.push_back(argv[i]);
  }
  try {
    if (callgrind) {
      char exe[PATH_MAX] = {};
      if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw purkinje::ResourceError("cannot find /proc/self/exe");
      // No worst-case bursts: every update() of the run is one of the counted ticks.
      const auto ticks = static_cast<std::size_t>(std::lround(o.seconds / 0.002));
      passed_on.insert(passed_on.begin(), exe);
      passed_on.push_back("--worst=0");
      const InstructionCount n = count_update_instructions(passed_on, ticks);
      if (json)
        std::printf("{\"engine\": \"%s\", \"instructions_per_tick\": %.0f, \"ticks\": %zu, \"instructions\": %llu}\n",
                    o.engine == EngineKind::kFast ? "fast" : "reference", n.per_tick, n.ticks,
                    static_cast<unsigned long long>(n.instructions));
      else
        std::printf("%s engine: %.0f instructions per tick in CerebellarController::update() (callgrind, %zu ticks)\n",
                    o.engine == EngineKind::kFast ? "fast" : "reference", n.per_tick, n.ticks);
      return 0;
    }
    const auto r = run_cerebellum_bench(o);
    std::fputs((json ? to_json(r) + "\n" : to_text(r)).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cerebellum: %s\n", e.what());
    return purkinje::app::exit_code_for(e);
  }
}
