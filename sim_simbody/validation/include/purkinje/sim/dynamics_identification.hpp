// Least-squares identification of a serial arm's dynamics from recordings of its joint
// angles, velocities and torques (`purkinje identify-dynamics`, docs/dynamics-validation.md).
//
// The recorded torque plus the assist spring's is linear in each link's ten inertial
// parameters and in three friction terms per joint: tau + assist(q) = Y(q, qdot, qddot) pi +
// viscous qdot + coulomb tanh(qdot / v) + offset. The solve is the URDF prior's MAP
// estimate: residuals weighted by each joint's noise, plus |x - x_URDF|^2 / spread^2 in the
// scaled pseudo-inertia coordinates (pseudo_inertia.hpp), minimised over rigid bodies and
// dissipative friction (constrained_least_squares.hpp). The Coulomb width v and the prior's
// spread are chosen by cross-validation over the fitted files. The URDF prior holds the
// parameters no motion can tell apart (outside the base parameters) and those the data
// hardly excites; the report names both.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/dynamics_recording.hpp"
#include "purkinje/sim/dynamics_validation.hpp"

namespace purkinje::sim {

struct IdentificationOptions {
  ValidationOptions preprocessing;
  // Widths of the smooth Coulomb sign tried, rad/s. The narrowest keeps the friction's slope
  // at rest, coulomb / v, a damping the simulated arm's step can carry.
  std::vector<double> coulomb_velocities_rad_s = {0.02, 0.05, 0.1, 0.2};
  // The prior's relative spread tried: how far from the URDF's scaled value a parameter may
  // plausibly lie (1 = by its own size).
  std::vector<double> prior_spreads = {0.01, 0.03, 0.1, 0.3, 1.0, 3.0};
  // J~ >= this times 1, J~ being scaled by the URDF link's mass and size: a body with its
  // mass and its spread about the COM each above 1 % of the URDF's, never a point or a rod
  // (a body in law only). Between 1e-6 and 1e-2 the Baxter recordings' held-out scores agree
  // to 0.1 % of the recorded torque: the bound shapes the split, not the fit.
  double min_pseudo_inertia_eigenvalue = 1e-2;
  // A recorded angle may lie this far outside its URDF <limit> (calibration, overshoot):
  // beyond it the recording is taken for one of another arm.
  double joint_range_margin_rad = 0.1;
};

// A combination of parameters the data informs less than the prior does.
struct WeakDirection {
  double information_ratio = 0.0;    // the data's information along it over the prior's
  std::vector<std::string> leading;  // its largest parameters ("left_w2 Izz"), scaled by their size
};

// One (width, spread) pair of the cross-validation: its weighted squared error on the folds left out.
struct CrossValidationScore {
  double coulomb_velocity_rad_s = 0.0;
  double prior_spread = 0.0;
  double error = 0.0;
};

struct IdentificationReport {
  std::vector<std::string> joints;
  std::vector<std::string> fit_files, test_files;
  std::size_t fit_samples = 0, test_samples = 0;
  double sample_period_s = 0.0;
  std::vector<int> velocity_lag_samples;  // fitted files, then test files
  AccelerationFilter filter;
  AssistSpring spring;

  IdentifiedDynamics dynamics;            // the result (source left empty)
  std::vector<double> urdf_mass_kg;       // the prior's, per link, beside the result's
  double coulomb_velocity_rad_s = 0.0;    // chosen by cross-validation
  double prior_spread = 0.0;              // chosen by cross-validation
  std::size_t folds = 0;                  // of the cross-validation
  std::vector<CrossValidationScore> cross_validation;  // the final round's, every pair tried
  std::vector<double> joint_noise_nm;     // the residual scale that weighted each joint
  bool constraints_active = false;        // the free minimum was not physical
  std::vector<std::string> at_bound;      // what the solve holds there: "left_e1 link", "left_s0 viscous"
  int solver_iterations = 0;
  bool solver_converged = false;

  std::size_t inertial_parameters = 0;    // 10 per link
  std::size_t base_parameters = 0;        // inertial combinations any motion can identify
  std::size_t friction_parameters = 0;    // 3 per joint
  std::vector<std::string> no_effect;     // standard parameters no joint torque depends on
  double condition_number = 0.0;          // weighted, scaled regressor on base parameters + friction
  std::vector<WeakDirection> weak_directions;
  std::vector<std::string> prior_held;    // not pinned by the data: posterior spread above half the prior's

  bool held_out = false;                  // false: the scores below are on the fitted files
  std::vector<double> recorded_rms_nm;
  std::vector<JointFit> urdf, urdf_spring, identified;
  std::vector<JointFit> configured;       // the arm's own identified dynamics, if it has them
  std::vector<JointFit> identified_on_fit;
};

// Throws RecordingError when a recording does not suit: none to fit, joints or periods that
// differ, too few samples, angles outside the arm's joint ranges; UrdfError for the URDF.
IdentificationReport identify_dynamics(const std::vector<DynamicsRecording>& fit,
                                       const std::vector<DynamicsRecording>& test, const ArmConfig& arm,
                                       const IdentificationOptions& options = {});

// Which of n files --holdout h keeps for testing: h indices spread evenly, floor((k + 1/2) n / h).
std::vector<std::size_t> holdout_indices(std::size_t files, std::size_t holdout);

std::string format_identification_table(const IdentificationReport& report);
std::string format_identification_json(const IdentificationReport& report);
// The parameter file an arm's `dynamics:` key names (config/arm/identified/*.yaml).
std::string format_identified_dynamics_yaml(const IdentificationReport& report, const std::string& arm_file);

}  // namespace purkinje::sim
