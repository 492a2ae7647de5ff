// `purkinje bench dds`: the state -> command round trip, beside how to get Cyclone's own
// ddsperf figure for the same machine and configuration.
#include <cstdio>
#include <exception>

#include "config/dds_config_file.hpp"
#include "config/exit_code.hpp"
#include "purkinje/hal/dds_round_trip.hpp"
#include "purkinje/types/error.hpp"
#include "run/json_writer.hpp"
#include "tools/commands.hpp"

namespace purkinje::app {

int bench_dds(const std::string& dds_file, std::size_t samples, bool one_process, bool json) {
  DdsFile file;
  try {
    file = load_dds_file(dds_file);
  } catch (const ConfigError& e) {
    return report_error(e);
  }
  hal::DdsConfig config = file.dds;
  config.state_topic = "rt/purkinje_bench/joint_states";
  config.command_topic = "rt/purkinje_bench/joint_command";
  const std::string uri = apply_cyclonedds_uri(file);
  hal::RoundTripOptions options;
  options.samples = samples;
  options.separate_process = !one_process;
  hal::RoundTripResult r;
  try {
    r = hal::measure_round_trip(config, options);
  } catch (const std::exception& e) {
    return report_error(e, "bench dds: ");
  }
  const char* mode = one_process ? "one process" : "two processes";
  if (json) {
    JsonWriter j;
    j.begin_object().field("domain_id", static_cast<std::uint64_t>(config.domain_id));
    j.field("cyclonedds_uri", uri).field("mode", mode).field("period_s", options.period_s);
    j.field("samples", static_cast<std::uint64_t>(r.samples)).field("lost", static_cast<std::uint64_t>(r.lost));
    j.field("round_trip_p50_us", r.p50_us).field("round_trip_p99_us", r.p99_us).field("round_trip_max_us", r.max_us);
    j.end_object();
    std::fputs(j.str().c_str(), stdout);
    return 0;
  }
  std::printf("DDS state -> command round trip, %s, domain %u, Cyclone config: %s\n", mode, config.domain_id,
              uri.empty() ? "Cyclone's defaults (set CYCLONEDDS_URI or cyclonedds_uri for loopback)" : uri.c_str());
  std::printf("  %zu states at %.0f Hz, %zu answered, %zu lost (no answer within %.0f ms)\n", samples,
              1.0 / options.period_s, r.samples, r.lost, options.timeout_s * 1e3);
  std::printf("  round trip p50 %.0f us   p99 %.0f us   max %.0f us\n", r.p50_us, r.p99_us, r.max_us);
  std::printf("Cyclone's own figure on the same machine and config (two shells, same CYCLONEDDS_URI):\n");
  std::printf("  ddsperf -i %u -D 10 pong\n  ddsperf -i %u -D 10 ping 500Hz\n", config.domain_id, config.domain_id);
  std::printf("ddsperf prints HALF the round trip (one way): compare our p50 with twice its median.\n");
  std::printf("Ours adds the hand-overs a controller pays: reader thread wake-up, the RT side's poll of the\n"
              "latest state (every 20 us here) and the publisher thread's poll of the command ring.\n");
  return 0;
}

}  // namespace purkinje::app
