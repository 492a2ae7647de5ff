// Numbers as the validation and identification reports print them: fixed width for the
// tables, JSON's null for an undefined figure (JSON has no NaN), per-joint fits as JSON.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "purkinje/json/json_string.hpp"
#include "purkinje/sim/dynamics_validation.hpp"

namespace purkinje::sim::detail {

inline std::string fixed(double value, int decimals, int width) {
  char buf[64];
  if (std::isfinite(value))
    std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, value);
  else
    std::snprintf(buf, sizeof buf, "%*s", width, "n/a");
  return buf;
}

inline std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

// {"joint": {"rms_nm": ..., "rms_pct": ..., "corr": ...}, ...}
inline std::string json_fits(const std::vector<std::string>& joints, const std::vector<JointFit>& fits) {
  std::string out = "{";
  for (std::size_t j = 0; j < joints.size(); ++j)
    out += (j > 0 ? ", " : "") + json_string(joints[j]) + ": {\"rms_nm\": " + json_number(fits[j].rms_nm) +
           ", \"rms_pct\": " + json_number(fits[j].rms_pct) + ", \"corr\": " + json_number(fits[j].corr) + "}";
  return out + "}";
}

}  // namespace purkinje::sim::detail
