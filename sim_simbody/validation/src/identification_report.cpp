// Text forms of an IdentificationReport: a table for people, JSON for scripts, and the
// parameter file an arm's `dynamics:` key names.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include "purkinje/json/json_string.hpp"
#include "purkinje/sim/dynamics_identification.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "report_numbers.hpp"

namespace purkinje::sim {
namespace {

using detail::fixed;
using detail::json_number;

std::string number(double value, const char* format = "%.4g") {
  if (!std::isfinite(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

std::string padded(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

// The models a table compares, with their column titles.
std::vector<std::pair<std::string, const std::vector<JointFit>*>> columns(const IdentificationReport& r) {
  std::vector<std::pair<std::string, const std::vector<JointFit>*>> out{{"URDF", &r.urdf}};
  if (r.spring.enabled) out.push_back({"URDF + spring", &r.urdf_spring});
  if (!r.configured.empty()) out.push_back({"arm's current", &r.configured});
  out.push_back({"identified", &r.identified});
  return out;
}

std::string score_table(const IdentificationReport& r, const std::string& indent) {
  const auto models = columns(r);
  std::size_t name_width = 5;
  for (const auto& j : r.joints) name_width = std::max(name_width, j.size() + 1);
  std::ostringstream out;
  out << indent << padded("joint", name_width) << "recorded";
  for (const auto& [title, fits] : models) out << " | " << padded(title, 14);
  out << "\n" << indent << padded("", name_width) << " RMS N m";
  for (std::size_t m = 0; m < models.size(); ++m) out << " | " << "N m    % RMS  ";
  out << "\n";
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    out << indent << padded(r.joints[j], name_width) << fixed(r.recorded_rms_nm[j], 3, 8);
    for (const auto& [title, fits] : models)
      out << " | " << fixed((*fits)[j].rms_nm, 3, 6) << fixed((*fits)[j].rms_pct, 1, 7) << "  ";
    out << "\n";
  }
  return out.str();
}

std::string json_numbers(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i > 0 ? ", " : "") + number(values[i], "%.8g");
  return out + "]";
}

std::string json_strings(const std::vector<std::string>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i > 0 ? ", " : "") + json_string(values[i]);
  return out + "]";
}

std::string json_cross_validation(const IdentificationReport& r) {
  std::string out = "[";
  for (std::size_t i = 0; i < r.cross_validation.size(); ++i) {
    const CrossValidationScore& s = r.cross_validation[i];
    out += (i > 0 ? ", " : "") + std::string("{\"coulomb_velocity_rad_s\": ") + number(s.coulomb_velocity_rad_s, "%.6g") +
           ", \"prior_spread\": " + number(s.prior_spread, "%.6g") + ", \"error\": " + number(s.error, "%.8g") + "}";
  }
  return out + "]";
}

std::string json_fits(const IdentificationReport& r, const std::vector<JointFit>& fits) {
  return detail::json_fits(r.joints, fits);
}

// Rounding residue (1e-70 where a symmetry makes a value zero) is written as the zero it is.
std::string yaml_list(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i)
    out += (i > 0 ? ", " : "") + number(std::abs(values[i]) < 1e-20 ? 0.0 : values[i], "%.8g");
  return out + "]";
}

// How much the choice mattered: the other pairs' cross-validated error above the best's.
std::string cross_validation_spread(const IdentificationReport& r) {
  if (r.cross_validation.size() < 2) return "";
  double best = r.cross_validation.front().error, worst = best;
  for (const CrossValidationScore& s : r.cross_validation) {
    best = std::min(best, s.error);
    worst = std::max(worst, s.error);
  }
  return " (the other pairs' error up to " + number(100.0 * (worst / best - 1.0), "%.2g") + " % above)";
}

}  // namespace

std::string format_identification_table(const IdentificationReport& r) {
  std::ostringstream out;
  out << "Dynamics identified from " << r.fit_files.size() << " file(s), " << r.fit_samples << " samples at "
      << r.sample_period_s << " s (" << std::lround(1.0 / r.sample_period_s) << " Hz)";
  if (r.held_out) out << "; scored on " << r.test_files.size() << " held-out file(s), " << r.test_samples << " samples";
  out << "\naccelerations: velocity low-passed at " << r.filter.cutoff_hz
      << " Hz (zero-phase Butterworth), central differences; " << r.filter.edge_trim_s
      << " s trimmed at each end\nangles shifted to the velocity's time by (samples, per file):";
  for (const int lag : r.velocity_lag_samples) out << " " << lag;
  std::vector<std::string> fit_names, test_names;
  for (const auto& f : r.fit_files) fit_names.push_back(base_name(f));
  for (const auto& f : r.test_files) test_names.push_back(base_name(f));
  out << "\nfitted: " << joined(fit_names, " ") << "\n";
  if (r.held_out) out << "held out: " << joined(test_names, " ") << "\n";
  out << "\nfit: joints weighted by their residual (N m):";
  for (const double s : r.joint_noise_nm) out << " " << number(s, "%.3g");
  out << "\n     Coulomb sign width " << r.coulomb_velocity_rad_s << " rad/s, URDF prior spread " << r.prior_spread
      << ", both by " << r.folds << "-fold cross-validation" << cross_validation_spread(r) << "\n"
      << "     physically consistent: "
      << (r.constraints_active ? "the free fit was not; constrained solve, " + std::to_string(r.solver_iterations) +
                                     " Newton steps" + (r.solver_converged ? "" : " (stopped before tolerance)") +
                                     "; at the bound: " + (r.at_bound.empty() ? "none" : joined(r.at_bound, ", "))
                               : std::string("the free fit already was"))
      << "\n\nidentifiability: " << r.inertial_parameters << " inertial parameters, " << r.base_parameters
      << " base combinations (any motion identifies no more), " << r.friction_parameters << " friction terms\n"
      << "  condition number (weighted, scaled, base + friction): " << number(r.condition_number, "%.3g") << "\n"
      << "  no effect on any torque: " << (r.no_effect.empty() ? "none" : joined(r.no_effect, ", ")) << "\n"
      << "  directions this data excites less than the prior: " << r.weak_directions.size() << "\n";
  for (const WeakDirection& w : r.weak_directions)
    out << "    " << number(w.information_ratio, "%.2g") << " of the prior's information: "
        << (w.leading.empty() ? "(spread over many)" : joined(w.leading, ", ")) << "\n";
  out << "  not pinned by the data (it narrows their spread by less than half; the prior and the bounds set them): "
      << (r.prior_held.empty() ? "none" : joined(r.prior_held, ", ")) << "\n";

  out << "\nidentified, per joint: the link's mass (the URDF's) and the joint's friction\n";
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const JointFriction& f = r.dynamics.friction[j];
    out << "  " << padded(r.joints[j], 10) << " mass " << fixed(r.dynamics.links[j].mass_kg, 3, 7) << " kg ("
        << fixed(j < r.urdf_mass_kg.size() ? r.urdf_mass_kg[j] : std::numeric_limits<double>::quiet_NaN(), 3, 6) << ")  viscous "
        << fixed(f.viscous_nms_per_rad, 3, 6) << " N m s/rad  Coulomb " << fixed(f.coulomb_nm, 3, 6)
        << " N m  offset " << fixed(f.offset_nm, 3, 6) << " N m\n";
  }
  out << "\n"
      << (r.held_out ? "held-out files" : "fitted files (nothing held out: --holdout N to test on unseen files)")
      << ", per joint: RMS of (model - recorded) and its % of the recorded RMS\n"
      << score_table(r, "");
  return out.str();
}

std::string format_identification_json(const IdentificationReport& r) {
  std::string out = "{\"sample_period_s\": " + number(r.sample_period_s, "%.6g") +
                    ", \"fit_files\": " + json_strings(r.fit_files) + ", \"test_files\": " + json_strings(r.test_files) +
                    ", \"fit_samples\": " + std::to_string(r.fit_samples) +
                    ", \"test_samples\": " + std::to_string(r.test_samples) +
                    ", \"held_out\": " + (r.held_out ? "true" : "false") +
                    ", \"coulomb_velocity_rad_s\": " + number(r.coulomb_velocity_rad_s, "%.6g") +
                    ", \"prior_spread\": " + number(r.prior_spread, "%.6g") + ", \"folds\": " + std::to_string(r.folds) +
                    ", \"cross_validation\": " + json_cross_validation(r) +
                    ", \"joint_noise_nm\": " + json_numbers(r.joint_noise_nm) +
                    ", \"constraints_active\": " + (r.constraints_active ? "true" : "false") +
                    ", \"at_bound\": " + json_strings(r.at_bound) +
                    ", \"inertial_parameters\": " + std::to_string(r.inertial_parameters) +
                    ", \"base_parameters\": " + std::to_string(r.base_parameters) +
                    ", \"friction_parameters\": " + std::to_string(r.friction_parameters) +
                    ", \"condition_number\": " + json_number(r.condition_number) +
                    ", \"no_effect\": " + json_strings(r.no_effect) + ", \"weak_directions\": [";
  for (std::size_t i = 0; i < r.weak_directions.size(); ++i)
    out += (i > 0 ? ", " : "") + std::string("{\"information_ratio\": ") +
           json_number(r.weak_directions[i].information_ratio) +
           ", \"leading\": " + json_strings(r.weak_directions[i].leading) + "}";
  out += "], \"prior_held\": " + json_strings(r.prior_held) + ", \"recorded_rms_nm\": {";
  for (std::size_t j = 0; j < r.joints.size(); ++j)
    out += (j > 0 ? ", " : "") + json_string(r.joints[j]) + ": " + json_number(r.recorded_rms_nm[j]);
  out += "}, \"urdf\": " + json_fits(r, r.urdf) + ", \"urdf_spring\": " + json_fits(r, r.urdf_spring);
  if (!r.configured.empty()) out += ", \"configured\": " + json_fits(r, r.configured);
  out += ", \"identified\": " + json_fits(r, r.identified) +
         ", \"identified_on_fit\": " + json_fits(r, r.identified_on_fit) + "}\n";
  return out;
}

std::string format_identified_dynamics_yaml(const IdentificationReport& r, const std::string& arm_file) {
  std::ostringstream out;
  std::vector<std::string> fit_names, test_names;
  for (const auto& f : r.fit_files) fit_names.push_back(base_name(f));
  for (const auto& f : r.test_files) test_names.push_back(base_name(f));
  out << "# Dynamics identified by `purkinje identify-dynamics` for the arm of " << base_name(arm_file)
      << ": per joint the moving link's\n# inertial values (link frame, welded links lumped in), replacing the "
         "URDF's, and the joint's friction,\n# replacing the URDF's damping. Name this file in the arm's YAML as "
         "`dynamics: <path>`.\n#\n"
      << "# fitted on " << r.fit_files.size() << " recording(s), " << r.fit_samples << " samples: "
      << joined(fit_names, " ") << "\n";
  if (r.held_out)
    out << "# held out " << r.test_files.size() << ", " << r.test_samples << " samples: " << joined(test_names, " ")
        << "\n";
  out << "# Coulomb sign width and URDF prior spread by " << r.folds
      << "-fold cross-validation; condition number " << number(r.condition_number, "%.3g") << ", "
      << r.base_parameters << " base of " << r.inertial_parameters << " inertial parameters\n#\n"
      << "# " << (r.held_out ? "held-out files" : "fitted files") << ": RMS of (model - recorded) and % of the recorded RMS\n"
      << score_table(r, "#   ") << "\n";
  out << "joints: [";
  for (std::size_t j = 0; j < r.joints.size(); ++j) out << (j > 0 ? ", " : "") << r.joints[j];
  out << "]\n\n# The S1 assist spring the torques were identified with; the arm must carry the same one.\n"
      << "identified_with_s1_assist_spring:\n  enabled: " << (r.spring.enabled ? "true" : "false")
      << "\n  offset_nm: " << number(r.spring.offset_nm, "%.8g") << "\n  slope_nm_per_rad: "
      << number(r.spring.slope_nm_per_rad, "%.8g") << "\n\nlinks:\n";
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const Inertial& in = r.dynamics.links[j];
    out << "  - joint: " << r.joints[j] << "\n    mass_kg: " << number(in.mass_kg, "%.8g")
        << "\n    com_m: " << yaml_list({in.com_m.begin(), in.com_m.end()})
        << "\n    inertia_com_kgm2: " << yaml_list({in.inertia_com_kgm2.begin(), in.inertia_com_kgm2.end()})
        << "  # ixx iyy izz ixy ixz iyz\n";
  }
  std::vector<double> viscous, coulomb, width, offset;
  for (const JointFriction& f : r.dynamics.friction) {
    viscous.push_back(f.viscous_nms_per_rad);
    coulomb.push_back(f.coulomb_nm);
    width.push_back(f.coulomb_velocity_rad_s);
    offset.push_back(f.offset_nm);
  }
  out << "\n# The joint supplies viscous qdot + coulomb tanh(qdot / coulomb_velocity) + offset beyond the rigid "
         "bodies' torque.\nfriction:\n  viscous_nms_per_rad: "
      << yaml_list(viscous) << "\n  coulomb_nm: " << yaml_list(coulomb) << "\n  coulomb_velocity_rad_s: "
      << yaml_list(width) << "\n  offset_nm: " << yaml_list(offset) << "\n";
  return out.str();
}

}  // namespace purkinje::sim
