// `purkinje bench cerebellum`: the cerebellar controller's cost per tick, without the arm.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "purkinje/cerebellar/cerebellum_bench.hpp"

namespace purkinje::app {

int bench_cerebellum(double seconds, const std::string& engine, bool json) {
  cerebellar::CerebellumBenchOptions options;
  options.seconds = seconds;
  options.engine = engine == "reference" ? cerebellar::EngineKind::kReference : cerebellar::EngineKind::kFast;
  try {
    const cerebellar::CerebellumBenchResult r = cerebellar::run_cerebellum_bench(options);
    std::fputs((json ? cerebellar::to_json(r) + "\n" : cerebellar::to_text(r)).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "purkinje: bench cerebellum: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace purkinje::app
