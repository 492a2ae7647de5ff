#include "run/dds_run_record.hpp"

#include <cstdio>

namespace purkinje::app {
namespace {

std::string hz_text(double hz) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", hz);
  return text;
}

}  // namespace

void record_dds(const DdsFile& file, const std::string& uri, const hal::DdsHardware& dds, RunTotals& totals) {
  const hal::DdsConfig& c = file.dds;
  totals.dds_settings = {{"config", file.file},
                         {"domain_id", std::to_string(c.domain_id)},
                         {"state_topic", c.state_topic},
                         {"command_topic", c.command_topic},
                         {"cyclonedds_uri", uri},
                         {"stale_after_ticks", std::to_string(c.stale_after_ticks)},
                         {"domain_source", file.domain_source},
                         {"discovery_range", file.discovery_range},
                         {"state_rate_hz", hz_text(c.state_rate_hz)},
                         {"suppress_gravity_compensation", c.suppress_gravity_compensation ? "true" : "false"}};
  const hal::DdsCounters n = dds.counters();
  totals.dds_counters = {{"accepted", n.accepted},
                         {"rejected_size", n.rejected_size},
                         {"rejected_missing_joint", n.rejected_missing_joint},
                         {"rejected_non_finite", n.rejected_non_finite},
                         {"rejected_old_stamp", n.rejected_old_stamp},
                         {"unknown_names", n.unknown_names},
                         {"stale_reads", n.stale_reads},
                         {"stale_episodes", n.stale_episodes},
                         {"commands_dropped", n.commands_dropped},
                         {"commands_published", n.commands_published},
                         {"commands_superseded", n.commands_superseded},
                         {"publish_errors", n.publish_errors},
                         {"rejected_other_writer", n.rejected_other_writer},
                         {"writer_changes", n.writer_changes},
                         {"state_writers", n.state_writers},
                         {"gravity_suppressions", n.gravity_suppressions},
                         {"live_published", n.live_published}};
}

}  // namespace purkinje::app
