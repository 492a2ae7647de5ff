// Text forms of a ValidationReport: a table for people, one JSON object for scripts.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "purkinje/json/json_string.hpp"
#include "purkinje/sim/dynamics_validation.hpp"
#include "report_numbers.hpp"

namespace purkinje::sim {
namespace {

using detail::fixed;
using detail::json_number;

std::string json_fits(const ValidationReport& report, const std::vector<JointFit>& fits) {
  return detail::json_fits(report.joints, fits);
}

}  // namespace

std::string format_table(const ValidationReport& report) {
  std::ostringstream out;
  out << "Inverse dynamics against recorded torque: " << report.files.size() << " file(s), "
      << report.samples << " samples at " << report.sample_period_s << " s ("
      << std::lround(1.0 / report.sample_period_s) << " Hz)\n"
      << "accelerations: velocity low-passed at " << report.filter.cutoff_hz
      << " Hz (zero-phase Butterworth), central differences; " << report.filter.edge_trim_s
      << " s trimmed at each end\n"
      << "angles shifted to the velocity's time by (samples, per file):";
  for (const int lag : report.velocity_lag_samples) out << " " << lag;
  out << "\n"
      << "model: URDF + "
      << (report.assist_spring_enabled ? "S1 assist spring" : "no assist spring")
      << "   bare: URDF only\n\n"
      << "joint  recorded |        model         |      bare URDF\n"
      << "        RMS N m | RMS N m  % RMS   corr | RMS N m  % RMS   corr\n";
  for (std::size_t j = 0; j < report.joints.size(); ++j) {
    const JointFit& w = report.with_corrections[j];
    const JointFit& b = report.without_corrections[j];
    char name[16];
    std::snprintf(name, sizeof name, "%-5s", report.joints[j].c_str());
    out << name << fixed(report.recorded_rms_nm[j], 3, 10) << " |"
        << fixed(w.rms_nm, 3, 8) << fixed(w.rms_pct, 1, 7) << fixed(w.corr, 3, 7) << " |"
        << fixed(b.rms_nm, 3, 8) << fixed(b.rms_pct, 1, 7) << fixed(b.corr, 3, 7) << "\n";
  }
  return out.str();
}

std::string format_json(const ValidationReport& report) {
  std::string out = "{\"sample_period_s\": " + json_number(report.sample_period_s) +
                    ", \"samples\": " + std::to_string(report.samples) +
                    ", \"assist_spring\": " + (report.assist_spring_enabled ? "true" : "false") +
                    ", \"cutoff_hz\": " + json_number(report.filter.cutoff_hz) +
                    ", \"joints\": " + json_fits(report, report.with_corrections) +
                    ", \"without_corrections\": " + json_fits(report, report.without_corrections) +
                    ", \"recorded_rms_nm\": {";
  for (std::size_t j = 0; j < report.joints.size(); ++j)
    out += (j > 0 ? ", " : "") + json_string(report.joints[j]) + ": " +
           json_number(report.recorded_rms_nm[j]);
  out += "}, \"velocity_lag_samples\": [";
  for (std::size_t i = 0; i < report.velocity_lag_samples.size(); ++i)
    out += (i > 0 ? ", " : "") + std::to_string(report.velocity_lag_samples[i]);
  out += "], \"files\": [";
  for (std::size_t i = 0; i < report.files.size(); ++i)
    out += (i > 0 ? ", " : "") + json_string(report.files[i]);
  return out + "]}\n";
}

}  // namespace purkinje::sim
