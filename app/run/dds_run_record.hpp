// The DDS part of summary.json: the settings in effect (domain and where it came from,
// discovery, topics, Cyclone configuration, stale rule, state rate, gravity suppression) and
// the backend's counters.
#pragma once

#include <string>

#include "config/dds_config_file.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "run/run_summary.hpp"

namespace purkinje::app {

void record_dds(const DdsFile& file, const std::string& uri, const hal::DdsHardware& dds, RunTotals& totals);

}  // namespace purkinje::app
