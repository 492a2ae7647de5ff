// Stand-alone `purkinje bench cerebellum`: bench_cerebellum [seconds] [fast|reference] [--json]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "purkinje/cerebellar/cerebellum_bench.hpp"

int main(int argc, char** argv) {
  purkinje::cerebellar::CerebellumBenchOptions o;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "reference") == 0) o.engine = purkinje::cerebellar::EngineKind::kReference;
    else if (std::strcmp(argv[i], "fast") == 0) o.engine = purkinje::cerebellar::EngineKind::kFast;
    else if (std::strncmp(argv[i], "--budget=", 9) == 0) o.ltd_budget_updates = std::atof(argv[i] + 9);
    else if (std::strncmp(argv[i], "--lag=", 6) == 0) o.lag_s = std::atof(argv[i] + 6);
    else o.seconds = std::atof(argv[i]);
  }
  try {
    const auto r = purkinje::cerebellar::run_cerebellum_bench(o);
    std::fputs((json ? purkinje::cerebellar::to_json(r) + "\n" : purkinje::cerebellar::to_text(r)).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cerebellum: %s\n", e.what());
    return 1;
  }
}
