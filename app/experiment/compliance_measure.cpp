#include "experiment/compliance_measure.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "run/plots.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Traces {
  std::map<std::uint64_t, TrialTrace> by_trial;
  const TrialTrace* find(std::uint64_t trial) const {
    auto it = by_trial.find(trial);
    return it == by_trial.end() ? nullptr : &it->second;
  }
};

Traces read_traces(const fs::path& stage_dir, std::uint64_t trials, const TaskConfig& task) {
  Traces t;
  const fs::path csv = stage_dir / "telemetry.csv";
  if (!fs::exists(csv)) return t;
  std::vector<std::uint64_t> all;
  for (std::uint64_t k = 0; k < trials; ++k) all.push_back(k);
  for (TrialTrace& tr : read_telemetry_traces(csv.string(), all, task.samples_per_trial, task.sample_period_s,
                                              kJointShortNames))
    t.by_trial[tr.trial] = std::move(tr);
  return t;
}

std::size_t sample_of(double t_s, double period_s) { return static_cast<std::size_t>(std::lround(t_s / period_s)); }

// The end effector's path over a trial.
std::vector<std::array<double, 3>> ee_path(const TrialTrace& t, const ForwardKinematics& fk) {
  std::vector<std::array<double, 3>> out;
  for (const JointVector& q : t.actual_rad) out.push_back(fk(q));
  return out;
}

// d tool / d q_j by central differences (1e-6 rad: the FK is smooth, its rounding 1e-16 m).
std::vector<std::array<double, 3>> jacobian_columns(const ForwardKinematics& fk, const JointVector& q) {
  std::vector<std::array<double, 3>> cols(kArmDof);
  constexpr double h = 1e-6;
  for (std::size_t j = 0; j < kArmDof; ++j) {
    JointVector a = q, b = q;
    a[j] += h, b[j] -= h;
    const auto pa = fk(a), pb = fk(b);
    for (int i = 0; i < 3; ++i) cols[j][i] = (pa[i] - pb[i]) / (2 * h);
  }
  return cols;
}

// One point's three step probes: Cartesian K from the tool's mean deflection, joint k from the
// joints' mean deflection and tau = J^T F at the baseline's pose in the window's middle.
PointStiffness point_stiffness(const Traces& traces, const std::vector<Probe>& probes, std::size_t point,
                               const ForwardKinematics& fk, double period_s) {
  Matrix forces, deflections, torques, joint_deflections;
  for (const Probe& p : probes) {
    if (p.point != point || p.frequency_hz > 0.0) continue;
    const TrialTrace* pushed = traces.find(p.trial);
    const TrialTrace* base = traces.find(p.baseline);
    if (!pushed || !base) return {};
    const std::size_t first = sample_of(p.onset_s + kProbeSettleS, period_s);
    const std::size_t last = sample_of(p.onset_s + kProbeHoldS, period_s);
    const auto x = ee_path(*pushed, fk), x0 = ee_path(*base, fk);
    std::vector<double> f(3, 0.0), d(3), dq(kArmDof), tau(kArmDof, 0.0);
    f[p.axis] = kProbeForceN;
    for (int i = 0; i < 3; ++i) {
      std::vector<double> a, b;
      for (std::size_t k = 0; k < x.size() && k < x0.size(); ++k) a.push_back(x[k][i]), b.push_back(x0[k][i]);
      d[i] = mean_deflection(a, b, first, last);
    }
    for (std::size_t j = 0; j < kArmDof; ++j) {
      std::vector<double> a, b;
      for (std::size_t k = 0; k < pushed->actual_rad.size() && k < base->actual_rad.size(); ++k)
        a.push_back(pushed->actual_rad[k][j]), b.push_back(base->actual_rad[k][j]);
      dq[j] = mean_deflection(a, b, first, last);
    }
    const auto cols = jacobian_columns(fk, base->actual_rad.at(std::min((first + last) / 2, base->actual_rad.size() - 1)));
    for (std::size_t j = 0; j < kArmDof; ++j)
      for (int i = 0; i < 3; ++i) tau[j] += cols[j][i] * f[i];
    forces.push_back(f), deflections.push_back(d), torques.push_back(tau), joint_deflections.push_back(dq);
  }
  return {cartesian_stiffness(forces, deflections), joint_stiffness(torques, joint_deflections)};
}

// |F| / |x| along the force's axis at its frequency over [kDynamicFitFromS, trial end).
double probe_dynamic(const Traces& traces, const Probe& p, const ForwardKinematics& fk, const TaskConfig& task) {
  const TrialTrace* pushed = traces.find(p.trial);
  const TrialTrace* base = traces.find(p.baseline);
  if (!pushed || !base) return kNaN;
  const auto x = ee_path(*pushed, fk), x0 = ee_path(*base, fk);
  std::vector<double> force, displacement;
  for (std::size_t k = 0; k < x.size() && k < x0.size(); ++k) {
    const double t_s = static_cast<double>(k) * task.sample_period_s - p.onset_s;
    force.push_back(kProbeForceN * std::sin(2.0 * M_PI * p.frequency_hz * t_s));
    displacement.push_back(x[k][p.axis] - x0[k][p.axis]);
  }
  return dynamic_stiffness(force, displacement, task.sample_period_s, p.frequency_hz,
                           sample_of(kDynamicFitFromS, task.sample_period_s), task.samples_per_trial);
}

void measure_mae(const fs::path& dir, double fraction, MeanSd& same, MeanSd& aligned) {
  const CsvColumns trials((dir / "trials.csv").string());
  const std::uint64_t n = trials.rows();
  const std::uint64_t from = n - std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(fraction * n)));
  same = mean_sd(trials.column("mae_rad"), from, n);
  aligned = mean_sd(trials.column("mae_aligned_rad"), from, n);
}

double at_trial(const CsvColumns& forces, const std::string& column, std::uint64_t trial) {
  const std::vector<double>& t = forces.column("trial");
  const std::vector<double>& v = forces.column(column);
  for (std::size_t i = 0; i < t.size() && i < v.size(); ++i)
    if (t[i] == static_cast<double>(trial)) return v[i];
  return kNaN;
}

void measure_contact(const fs::path& dir, const CompliancePlan& plan, ControllerMeasures& m) {
  const ContactTrials& at = plan.contact;
  const CsvColumns f((dir / "forces.csv").string());
  const double period_s = 0.002 + 1e-9;  // the first sample of a wall there from start_s
  m.obstacle_inside = at_trial(f, "block_onset_s", at.obstacle) <= plan.obstacle_at_s - kObstacleLeadS + period_s;
  m.block_inside = at_trial(f, "block_onset_s", at.block) <= period_s;
  m.obstacle_peak_n = at_trial(f, "block_transient_peak_n", at.obstacle);
  m.obstacle_quasi_static_n = at_trial(f, "block_quasi_static_n", at.obstacle);
  m.block_peak_n = at_trial(f, "block_transient_peak_n", at.block);
  m.block_quasi_static_n = at_trial(f, "block_quasi_static_n", at.block);
  m.guide_peak_n = at_trial(f, "guide_peak_n", at.guide);
  m.guide_person_work_j = at_trial(f, "guide_person_work_j", at.guide);
  m.guide_arm_work_j = at_trial(f, "guide_arm_work_j", at.guide);
}

double static_stiffness(const std::vector<PointStiffness>& points) {
  double log_sum = 0.0;
  for (const PointStiffness& p : points) {
    if (!p.cartesian.valid || p.cartesian.eigenvalues[0] <= 0.0) return kNaN;
    for (double e : p.cartesian.eigenvalues) log_sum += std::log(e) / 3.0;
  }
  return points.empty() ? kNaN : std::exp(log_sum / static_cast<double>(points.size()));
}

}  // namespace

ControllerMeasures measure_controller(const CompliancePlan& plan, const ComplianceController& k,
                                      const std::string& out_dir, const ForwardKinematics& fk) {
  const TaskConfig circle = load_task(plan.plan.circle_task_file);
  const fs::path out(out_dir);
  ControllerMeasures m;
  const Stage* track = plan.plan.find(k.track);
  const Traces traces = read_traces(out / k.track, track ? track->trials : 0, circle);
  for (std::size_t p = 0; p < plan.point_times_s.size(); ++p)
    m.track.push_back(point_stiffness(traces, plan.track_probes, p, fk, circle.sample_period_s));
  for (const Probe& p : plan.track_probes) {
    if (p.frequency_hz <= 0.0) continue;
    const std::size_t f = p.frequency_hz == kDynamicHz[0] ? 0 : 1;
    m.dynamic_n_per_m[f][p.axis] = probe_dynamic(traces, p, fk, circle);
  }
  for (std::size_t p = 0; p < k.hold.size(); ++p) {
    const Stage* hold = plan.plan.find(k.hold[p]);
    m.hold.push_back(point_stiffness(read_traces(out / k.hold[p], hold ? hold->trials : 0, circle), plan.hold_probes, p,
                                     fk, circle.sample_period_s));
  }
  m.static_stiffness_n_per_m = static_stiffness(m.track);
  const auto& hz1 = m.dynamic_n_per_m[0];
  m.frontier_stiffness_n_per_m = std::cbrt(hz1[0] * hz1[1] * hz1[2]);
  if (!k.circle.empty()) measure_mae(out / k.circle, plan.mae_final_fraction, m.circle_mae, m.circle_mae_aligned);
  if (!k.eight.empty()) measure_mae(out / k.eight, plan.mae_final_fraction, m.eight_mae, m.eight_mae_aligned);
  if (!k.contact.empty()) measure_contact(out / k.contact, plan, m);
  return m;
}

FrontierNumbers frontier_numbers(std::vector<std::array<double, 2>> curve, double mae, double stiffness) {
  curve.erase(std::remove_if(curve.begin(), curve.end(),
                             [](const auto& p) { return !(p[0] > 0.0 && p[1] > 0.0); }),
              curve.end());
  std::sort(curve.begin(), curve.end());
  // Linear in (log K, log MAE) between neighbours; `from` 0 looks up MAE by K, 1 K by MAE.
  const auto lookup = [&](int from, double x) {
    for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
      const double a = std::log(curve[i][from]), b = std::log(curve[i + 1][from]), lx = std::log(x);
      if ((lx - a) * (lx - b) > 0.0 || a == b) continue;
      const double w = (lx - a) / (b - a);
      return std::exp((1 - w) * std::log(curve[i][1 - from]) + w * std::log(curve[i + 1][1 - from]));
    }
    return kNaN;
  };
  return {lookup(1, mae), lookup(0, stiffness)};
}

}  // namespace purkinje::app
