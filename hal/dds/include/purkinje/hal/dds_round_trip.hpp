// State -> command round trip over DDS, for `purkinje bench dds`: a robot endpoint
// publishes a state, DdsHardware read() sees it and write() answers, the endpoint
// receives the command. The controller side polls read() instead of running a periodic
// loop, so the figure is transport plus thread hand-over, not tick phase.
#pragma once

#include <cstddef>

#include "purkinje/hal/dds_config.hpp"

namespace purkinje::hal {

struct RoundTripOptions {
  std::size_t samples = 1000;
  double period_s = 0.002;  // one state per period, as a 500 Hz robot publishes
  double timeout_s = 0.1;   // a command later than this counts as lost
  // Controller side in a forked child, so samples cross loopback UDP as they do between
  // two programs (and as ddsperf measures). Needs a process that has not created any DDS
  // entity yet. In one process Cyclone delivers locally, without the network.
  bool separate_process = true;
};

struct RoundTripResult {
  std::size_t samples = 0;  // answered
  std::size_t lost = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

// Off-RT. `config` needs joint_names; its first joint carries the sequence number.
// Throws DdsError on a DDS failure, ResourceError when it cannot fork.
RoundTripResult measure_round_trip(const DdsConfig& config, const RoundTripOptions& options);

}  // namespace purkinje::hal
