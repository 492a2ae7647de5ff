#include "purkinje/sim/dynamics_identification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "identification_normal_equations.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/constrained_least_squares.hpp"
#include "purkinje/sim/identified_chain.hpp"
#include "purkinje/sim/pseudo_inertia.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::sim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr const char* kParameterNames[kParametersPerLink] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                                             "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
constexpr const char* kFrictionNames[kFrictionTerms] = {"viscous", "offset", "coulomb"};
// A direction's parameter is named when it carries this share of the direction (unit norm).
constexpr double kLeadingShare = 0.3;
// A parameter is "held by the prior" when the data narrows its spread by less than half.
constexpr double kPriorHeldRatio = 0.5;

RecordingError recording_error(const DynamicsRecording& rec, std::size_t sample, const std::string& what) {
  const std::size_t line = sample < rec.lines.size() ? rec.lines[sample] : 0;
  return RecordingError(rec.path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

void check_matches_arm(const DynamicsRecording& rec, const Chain& chain, const std::vector<std::string>& joints,
                       double margin_rad) {
  if (rec.joints != joints)
    throw RecordingError(rec.path + ": its joints are not the arm's (expected columns for " +
                         std::to_string(joints.size()) + " joints in the arm's order)");
  for (std::size_t k = 0; k < rec.q.size(); ++k) {
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const ChainJoint& joint = chain.joints[j];
      const double q = rec.q[k][j];
      if (q >= joint.lower_rad - margin_rad && q <= joint.upper_rad + margin_rad) continue;
      std::ostringstream what;
      what << "ang_" << joints[j] << " = " << q << " rad lies outside the arm's range for " << joint.name << ", ["
           << joint.lower_rad << ", " << joint.upper_rad << "] rad (URDF <limit>) widened by " << margin_rad
           << " rad: a recording of another arm, or of its joints in another order?";
      throw recording_error(rec, k, what.str());
    }
  }
}

// Contiguous thirds of a file when there are too few files to leave one out.
std::size_t segments_per_file(std::size_t fit_files) { return fit_files >= 3 ? 1 : 3; }

struct Fit {
  VectorXd x;
  ConstrainedSolution solution;
};

struct Problem {
  Layout layout;
  std::vector<SegmentGram> segments;
  VectorXd prior;  // x of the URDF
  ParameterConstraints constraints;
  std::vector<Eigen::Matrix<double, 10, 10>> to_standard;  // T per link
  std::vector<LinkScale> scales;
  std::vector<double> widths_rad_s;

  Fit solve(const WeightedSystem& data, double spread) const {
    const auto n = static_cast<Eigen::Index>(layout.size());
    const double precision = 1.0 / (spread * spread);
    const MatrixXd P = data.H + precision * MatrixXd::Identity(n, n);
    const VectorXd q = data.g + precision * prior;
    Fit f;
    f.solution = solve_constrained_least_squares(P, q, constraints);
    f.x = f.solution.x;
    return f;
  }
};

// Leave-one-fold-out error of each (width, spread), weighted; the best pair.
struct Choice {
  std::size_t width = 0;
  double spread = 1.0;
};

Choice cross_validate(const Problem& p, const std::vector<double>& weights, const std::vector<double>& spreads,
                      std::vector<CrossValidationScore>& scores) {
  Choice best;
  scores.clear();
  double best_error = std::numeric_limits<double>::infinity();
  for (std::size_t w = 0; w < p.widths_rad_s.size(); ++w) {
    std::vector<WeightedSystem> per_segment;
    for (const SegmentGram& s : p.segments) per_segment.push_back(weighted_system(p.layout, {&s}, weights, w));
    WeightedSystem total = per_segment.front();
    for (std::size_t s = 1; s < per_segment.size(); ++s) total += per_segment[s];
    for (const double spread : spreads) {
      double error = 0.0;
      for (const WeightedSystem& held : per_segment) {
        WeightedSystem rest = total;
        rest -= held;
        error += held.residual_sq(p.solve(rest, spread).x);
      }
      scores.push_back({p.widths_rad_s[w], spread, error});
      if (error < best_error) {
        best_error = error;
        best = {w, spread};
      }
    }
  }
  return best;
}

// Per joint, RMS of the fitted residual over every segment: the noise that weights it next.
std::vector<double> joint_noise_nm(const Problem& p, const VectorXd& x, std::size_t width) {
  std::vector<double> out;
  for (std::size_t j = 0; j < p.layout.dof; ++j) {
    double sq = 0.0, rows = 0.0, yy = 0.0;
    for (const SegmentGram& s : p.segments) {
      sq += joint_residual_sq(p.layout, s[j], j, width, x);
      rows += static_cast<double>(s[j].rows);
      yy += s[j].yy;
    }
    // A floor far below any sensor's noise, so an exact synthetic fit still weights finitely.
    out.push_back(std::sqrt(std::max(sq, 1e-18 * yy) / rows) + 1e-12);
  }
  return out;
}

std::vector<double> weights_of(const std::vector<double>& noise_nm) {
  std::vector<double> w;
  for (const double s : noise_nm) w.push_back(1.0 / (s * s));
  return w;
}

// The standard parameters (scaled by their own size) and friction of coordinates x, per link.
VectorXd named_components(const Problem& p, const VectorXd& x) {
  VectorXd out(x.size());
  for (std::size_t i = 0; i < p.layout.dof; ++i) {
    const auto at = static_cast<Eigen::Index>(kParametersPerLink * i);
    const Eigen::Matrix<double, 10, 1> pi = p.to_standard[i] * x.segment<10>(at);
    const LinkParameters scale = standard_parameter_scales(p.scales[i]);
    for (std::size_t k = 0; k < kParametersPerLink; ++k)
      out[at + static_cast<Eigen::Index>(k)] = pi[static_cast<Eigen::Index>(k)] / scale[k];
  }
  const auto f0 = static_cast<Eigen::Index>(p.layout.inertial());
  out.tail(x.size() - f0) = x.tail(x.size() - f0);
  return out;
}

std::string parameter_name(const Layout& layout, const std::vector<std::string>& joints, std::size_t k) {
  if (k < layout.inertial()) return joints[k / kParametersPerLink] + " " + kParameterNames[k % kParametersPerLink];
  const std::size_t f = k - layout.inertial();
  return joints[f / kFrictionTerms] + " " + kFrictionNames[f % kFrictionTerms];
}

// The structural row space of the regressor: random states over the joints' ranges (any
// motion's torques lie in it), and the standard parameters no torque depends on.
struct Structure {
  MatrixXd base;  // inertial coordinates x -> base combinations, orthonormal columns
  std::vector<std::size_t> no_effect;
};

Structure structural_identifiability(const Problem& p, const Chain& chain) {
  const std::size_t n = p.layout.dof, cols = p.layout.inertial();
  const DynamicsRegressor regressor(chain);
  constexpr std::size_t kStates = 40;  // 40 n rows for 10 n columns
  std::mt19937_64 random(20240611);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(random() >> 11) * 0x1.0p-53;
  };
  MatrixXd scaled(static_cast<Eigen::Index>(kStates * n), static_cast<Eigen::Index>(cols));
  MatrixXd standard(scaled.rows(), scaled.cols());
  std::vector<double> rows(n * cols);
  for (std::size_t s = 0; s < kStates; ++s) {
    JointVector q{}, qdot{}, qddot{};
    for (std::size_t j = 0; j < n; ++j) {
      q[j] = uniform(chain.joints[j].lower_rad, chain.joints[j].upper_rad);
      qdot[j] = uniform(-1.0, 1.0);
      qddot[j] = uniform(-1.0, 1.0);
    }
    regressor.evaluate(q, qdot, qddot, rows.data());
    for (std::size_t j = 0; j < n; ++j) {
      const auto r = static_cast<Eigen::Index>(s * n + j);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Map<const Eigen::Matrix<double, 1, 10>> y(rows.data() + j * cols + kParametersPerLink * i);
        const auto at = static_cast<Eigen::Index>(kParametersPerLink * i);
        scaled.block<1, 10>(r, at) = y * p.to_standard[i];
        const LinkParameters scale = standard_parameter_scales(p.scales[i]);
        for (std::size_t k = 0; k < kParametersPerLink; ++k)
          standard(r, at + static_cast<Eigen::Index>(k)) = y[static_cast<Eigen::Index>(k)] * scale[k];
      }
    }
  }
  // Exact zeros sit at rounding level, 1e-16 of the largest; 1e-9 leaves them far apart.
  constexpr double kRankTolerance = 1e-9;
  const Eigen::JacobiSVD<MatrixXd> svd(scaled, Eigen::ComputeFullV);
  const VectorXd& sigma = svd.singularValues();
  Eigen::Index rank = 0;
  while (rank < sigma.size() && sigma[rank] > kRankTolerance * sigma[0]) ++rank;
  Structure out;
  out.base = svd.matrixV().leftCols(rank);
  const double largest = standard.colwise().norm().maxCoeff();
  for (std::size_t k = 0; k < cols; ++k)
    if (standard.col(static_cast<Eigen::Index>(k)).norm() <= kRankTolerance * largest) out.no_effect.push_back(k);
  return out;
}

void describe_identifiability(const Problem& p, const Chain& chain, const WeightedSystem& data, double spread,
                              IdentificationReport& report) {
  const Structure structure = structural_identifiability(p, chain);
  const auto n_inertial = static_cast<Eigen::Index>(p.layout.inertial());
  const auto n_friction = static_cast<Eigen::Index>(p.layout.size()) - n_inertial;
  report.inertial_parameters = p.layout.inertial();
  report.base_parameters = static_cast<std::size_t>(structure.base.cols());
  report.friction_parameters = static_cast<std::size_t>(n_friction);
  for (const std::size_t k : structure.no_effect) report.no_effect.push_back(parameter_name(p.layout, report.joints, k));

  // Base parameters and friction: the data's information matrix there.
  MatrixXd B = MatrixXd::Zero(n_inertial + n_friction, structure.base.cols() + n_friction);
  B.topLeftCorner(n_inertial, structure.base.cols()) = structure.base;
  B.bottomRightCorner(n_friction, n_friction).setIdentity();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> info(B.transpose() * data.H * B);
  const VectorXd& lambda = info.eigenvalues();  // ascending
  report.condition_number =
      lambda[0] > 0.0 ? std::sqrt(lambda[lambda.size() - 1] / lambda[0]) : std::numeric_limits<double>::infinity();
  const double prior_information = 1.0 / (spread * spread);
  for (Eigen::Index k = 0; k < lambda.size() && lambda[k] < prior_information; ++k) {
    VectorXd c = named_components(p, B * info.eigenvectors().col(k));
    c /= c.norm();
    std::vector<Eigen::Index> order(static_cast<std::size_t>(c.size()));
    for (Eigen::Index i = 0; i < c.size(); ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return std::abs(c[a]) > std::abs(c[b]); });
    WeakDirection weak;
    weak.information_ratio = std::max(lambda[k], 0.0) / prior_information;
    for (std::size_t i = 0; i < 4 && std::abs(c[order[i]]) >= kLeadingShare; ++i)
      weak.leading.push_back(parameter_name(p.layout, report.joints, static_cast<std::size_t>(order[i])));
    report.weak_directions.push_back(weak);
  }

  // Posterior against prior spread of each named parameter (both in its own scale).
  const auto size = static_cast<Eigen::Index>(p.layout.size());
  const MatrixXd posterior =
      (data.H + prior_information * MatrixXd::Identity(size, size)).ldlt().solve(MatrixXd::Identity(size, size));
  MatrixXd L = MatrixXd::Zero(size, size);  // x -> named components
  for (Eigen::Index k = 0; k < size; ++k) L.col(k) = named_components(p, VectorXd::Unit(size, k));
  const VectorXd post = (L * posterior * L.transpose()).diagonal();
  const VectorXd prior = (L * L.transpose()).diagonal() / prior_information;
  for (Eigen::Index k = 0; k < size; ++k) {
    const bool no_effect = std::find(structure.no_effect.begin(), structure.no_effect.end(),
                                     static_cast<std::size_t>(k)) != structure.no_effect.end();
    if (!no_effect && std::sqrt(post[k] / prior[k]) > kPriorHeldRatio)
      report.prior_held.push_back(parameter_name(p.layout, report.joints, static_cast<std::size_t>(k)));
  }
}

// The links held at the rigid-body bound and the friction terms held at zero: within ten
// times the bound (the barrier leaves the optimum a hair inside it).
std::vector<std::string> at_bound(const Problem& p, const VectorXd& x, const std::vector<std::string>& joints) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < p.layout.dof; ++i)
    if (smallest_eigenvalue(x.segment<10>(static_cast<Eigen::Index>(kParametersPerLink * i))) <
        10.0 * p.constraints.min_eigenvalue)
      out.push_back(joints[i] + " link");
  for (const std::size_t k : p.constraints.nonnegative)
    if (x[static_cast<Eigen::Index>(k)] < 1e-6) out.push_back(parameter_name(p.layout, joints, k));
  return out;
}

IdentifiedDynamics dynamics_of(const Problem& p, const VectorXd& x, std::size_t width) {
  IdentifiedDynamics d;
  for (std::size_t i = 0; i < p.layout.dof; ++i) {
    const Eigen::Matrix<double, 10, 1> pi =
        p.to_standard[i] * x.segment<10>(static_cast<Eigen::Index>(kParametersPerLink * i));
    LinkParameters standard{};
    for (std::size_t k = 0; k < kParametersPerLink; ++k) standard[k] = pi[static_cast<Eigen::Index>(k)];
    d.links.push_back(inertial_from_parameters(standard));
    JointFriction f;
    f.viscous_nms_per_rad = x[static_cast<Eigen::Index>(p.layout.friction(i, 0))];
    f.offset_nm = x[static_cast<Eigen::Index>(p.layout.friction(i, 1))];
    f.coulomb_nm = x[static_cast<Eigen::Index>(p.layout.friction(i, 2))];
    f.coulomb_velocity_rad_s = p.widths_rad_s[width];
    d.friction.push_back(f);
  }
  return d;
}

Problem set_up(const Chain& chain, const std::vector<double>& widths, double min_eigenvalue) {
  Problem p;
  p.layout = {chain.joints.size(), widths.size()};
  p.widths_rad_s = widths;
  p.prior = VectorXd::Zero(static_cast<Eigen::Index>(p.layout.size()));
  for (std::size_t i = 0; i < p.layout.dof; ++i) {
    const ChainJoint& joint = chain.joints[i];
    p.scales.push_back(link_scale(joint.lumped));
    p.to_standard.push_back(standard_from_scaled(p.scales.back()));
    const LinkParameters pi = link_parameters(joint.lumped);
    const auto at = static_cast<Eigen::Index>(kParametersPerLink * i);
    p.prior.segment<10>(at) = p.to_standard.back().inverse() * Eigen::Map<const Eigen::Matrix<double, 10, 1>>(pi.data());
    p.constraints.rigid_bodies.push_back(static_cast<std::size_t>(at));
    // The URDF's damping and Coulomb friction are the friction's prior; its offset is zero.
    p.prior[static_cast<Eigen::Index>(p.layout.friction(i, 0))] = joint.damping_nms_per_rad;
    p.prior[static_cast<Eigen::Index>(p.layout.friction(i, 2))] = joint.friction_nm;
    p.constraints.nonnegative.push_back(p.layout.friction(i, 0));
    p.constraints.nonnegative.push_back(p.layout.friction(i, 2));
  }
  p.constraints.min_eigenvalue = min_eigenvalue;
  return p;
}

std::vector<MotionSamples> prepare_all(const std::vector<DynamicsRecording>& recordings, const Chain& chain,
                                       const ArmConfig& arm, const IdentificationOptions& options,
                                       IdentificationReport& report) {
  std::vector<MotionSamples> out;
  for (const DynamicsRecording& rec : recordings) {
    check_matches_arm(rec, chain, arm.joints, options.joint_range_margin_rad);
    out.push_back(prepare_motion(rec, options.preprocessing));
    report.velocity_lag_samples.push_back(out.back().velocity_lag_samples);
  }
  return out;
}

std::size_t count_samples(const std::vector<MotionSamples>& samples) {
  std::size_t n = 0;
  for (const MotionSamples& m : samples) n += m.q.size();
  return n;
}

}  // namespace

std::vector<std::size_t> holdout_indices(std::size_t files, std::size_t holdout) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < holdout && holdout <= files; ++k) out.push_back((2 * k + 1) * files / (2 * holdout));
  return out;
}

IdentificationReport identify_dynamics(const std::vector<DynamicsRecording>& fit,
                                       const std::vector<DynamicsRecording>& test, const ArmConfig& arm,
                                       const IdentificationOptions& options) {
  if (fit.empty()) throw RecordingError("identify_dynamics: no recordings to fit");
  if (options.coulomb_velocities_rad_s.empty() || options.prior_spreads.empty())
    throw ConfigError("identify_dynamics: the Coulomb widths and prior spreads to try must not be empty");
  std::vector<DynamicsRecording> all = fit;
  all.insert(all.end(), test.begin(), test.end());
  check_compatible(all);

  IdentificationReport report;
  report.joints = arm.joints;
  report.sample_period_s = fit.front().sample_period_s;
  report.filter = options.preprocessing.filter;
  report.spring = arm.s1_assist;
  for (const auto& r : fit) report.fit_files.push_back(r.path);
  for (const auto& r : test) report.test_files.push_back(r.path);

  const Chain chain = load_urdf_chain(arm.urdf_path, arm.base_link, arm.joints);
  const std::vector<MotionSamples> fit_samples = prepare_all(fit, chain, arm, options, report);
  const std::vector<MotionSamples> test_samples = prepare_all(test, chain, arm, options, report);
  report.fit_samples = count_samples(fit_samples);
  report.test_samples = count_samples(test_samples);

  Problem p = set_up(chain, options.coulomb_velocities_rad_s, options.min_pseudo_inertia_eigenvalue);
  if (report.fit_samples < p.layout.size())
    throw RecordingError("the fitted recordings keep " + std::to_string(report.fit_samples) +
                         " samples after trimming the ends, fewer than the " + std::to_string(p.layout.size()) +
                         " parameters to identify (expected longer recordings)");
  const ArmModel spring_model(chain, arm.s1_assist);
  p.segments = accumulate_normal_equations(p.layout, chain, p.to_standard, spring_model, fit_samples,
                                           segments_per_file(fit.size()), p.widths_rad_s);
  report.folds = p.segments.size();

  // Weights from the URDF's own residual, then from the fit's: two rounds of cross-validation.
  std::vector<double> noise = joint_noise_nm(p, p.prior, 0);
  Choice choice;
  Fit result;
  for (int round = 0; round < 2; ++round) {
    choice = cross_validate(p, weights_of(noise), options.prior_spreads, report.cross_validation);
    std::vector<const SegmentGram*> every;
    for (const SegmentGram& s : p.segments) every.push_back(&s);
    report.joint_noise_nm = noise;
    const WeightedSystem data = weighted_system(p.layout, every, weights_of(noise), choice.width);
    result = p.solve(data, choice.spread);
    if (round == 1) describe_identifiability(p, chain, data, choice.spread, report);
    noise = joint_noise_nm(p, result.x, choice.width);
  }
  report.coulomb_velocity_rad_s = p.widths_rad_s[choice.width];
  report.prior_spread = choice.spread;
  report.constraints_active = result.solution.iterations > 0;
  if (report.constraints_active) report.at_bound = at_bound(p, result.x, report.joints);
  report.solver_iterations = result.solution.iterations;
  report.solver_converged = result.solution.converged;
  report.dynamics = dynamics_of(p, result.x, choice.width);
  for (const ChainJoint& joint : chain.joints) report.urdf_mass_kg.push_back(joint.lumped.mass_kg);

  IdentifiedDynamics scored = report.dynamics;
  scored.source = "identified";
  const Chain identified_chain = with_identified_dynamics(chain, scored);
  AssistSpring no_spring = arm.s1_assist;
  no_spring.enabled = false;
  report.held_out = !test_samples.empty();
  const std::vector<MotionSamples>& scored_on = report.held_out ? test_samples : fit_samples;
  report.recorded_rms_nm = recorded_rms_nm(scored_on, chain.joints.size());
  report.urdf = score_model(ArmModel(chain, no_spring), scored_on);
  report.urdf_spring = score_model(spring_model, scored_on);
  const ArmModel identified(identified_chain, arm.s1_assist, report.dynamics.friction);
  report.identified = score_model(identified, scored_on);
  report.identified_on_fit = score_model(identified, fit_samples);
  if (arm.dynamics) report.configured = score_model(ArmModel(load_arm_chain(arm), arm.s1_assist, arm_friction(arm)), scored_on);
  return report;
}

}  // namespace purkinje::sim
