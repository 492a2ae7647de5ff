#include "run/run_options.hpp"

namespace purkinje::app {

const char* to_string(TelemetryMode mode) {
  switch (mode) {
    case TelemetryMode::kAll: return "all";
    case TelemetryMode::kNone: return "none";
    case TelemetryMode::kFirstLast: break;
  }
  return "first-last";
}

}  // namespace purkinje::app
