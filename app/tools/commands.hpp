// The program's other sub-commands; each returns the process exit code.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace purkinje::app {

// Lists the controller plugins in the search path, with ABI version or why they fail.
int list_plugins();

// State -> command round trip over DDS (hal::measure_round_trip) on the config's domain,
// on topics of its own (a robot on the domain never sees the bench's numbered states).
int bench_dds(const std::string& dds_file, std::size_t samples, bool one_process, bool json);

// The cerebellar controller alone on the circle task (cerebellum_bench.hpp); engine fast|reference.
// With callgrind, the instructions per update() instead (the bench rerun under valgrind).
struct BenchCerebellumOptions {
  double seconds = 10.0;
  std::string engine = "fast";
  bool json = false;
  bool callgrind = false;
  std::size_t worst_bursts = 10;  // CF bursts in every micro-complex at once, 100 steps apart
};
int bench_cerebellum(const BenchCerebellumOptions& options);

// `purkinje ctl --run DIR WORDS...`: sends one request (status, stop, estop, switch NAME, load PATH)
// to the run whose --out folder is DIR and prints its JSON reply. Exit 0 when the reply says
// "ok":true, 1 when it says false or no run serves DIR, 2 on a malformed request.
int control_run(const std::string& run_dir, const std::vector<std::string>& words);

}  // namespace purkinje::app
