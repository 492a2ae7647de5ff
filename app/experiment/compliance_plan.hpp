// The stages of `experiment compliance`, on their own or as a stage group of `experiment paper`:
// per controller (the position PID at its gains scaled by s, the factory controller, the
// cerebellum before learning, after learning and after learning the payload and the band) force
// probes while it tracks the circle and while it holds three of its poses, its MAE on the circle
// and the eight, and its contacts (a rigid obstacle at the circle's fastest point, the person in
// the path, the guiding person). The rules and levels are fixed here, the same for every
// controller (docs/compliance.md). Off-RT, before any stage starts.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "experiment/gain_rule.hpp"
#include "experiment/plan.hpp"

namespace purkinje::app {

// 4 N: a few newtons, under the paper's one-finger push (5 N); on the stiffest controller it
// deflects the hand ~1 mm, far above the simulation's 1e-5 rad accuracy, on the softest a few cm.
inline constexpr double kProbeForceN = 4.0;
inline constexpr double kProbeHoldS = 1.0;    // a step is held this long
inline constexpr double kProbeSettleS = 0.5;  // its deflection is the mean over [onset + 0.5, onset + 1.0)
// The three points of the circle: step onsets in the trial; the point is the window's middle.
inline constexpr std::array<double, 3> kProbeOnsetsS = {0.0, 0.45, 0.9};
inline constexpr std::array<double, 2> kDynamicHz = {1.0, 5.0};
inline constexpr double kDynamicFitFromS = 1.0;  // the sinusoid from 0 s; fitted over [1 s, 2 s): whole periods
// The rigid obstacle: 20 x the person in the path's 5000 N/m, the same damper; it appears 0.5 s
// before the desired path reaches it, while the arm is a quarter circle away on its free side.
inline constexpr double kObstacleStiffnessNPerM = 1e5;
inline constexpr double kObstacleDampingNsPerM = 50.0;
// The fastest point where the contact fits in the trial: from kObstacleLeadS to 1 s before its
// end (the transient 0.5 s, then the quasi-static force; the circle's speed is uniform to 1 %).
inline constexpr double kObstacleLeadS = 0.5;
inline constexpr double kObstacleAfterS = 1.0;

// One probed trial and the same trial without the force (the one before it).
struct Probe {
  std::uint64_t trial = 0, baseline = 0;
  std::size_t point = 0;    // 0..2: kProbeOnsetsS (tracking) or the held pose
  std::size_t axis = 0;     // 0 x, 1 y, 2 z (base frame)
  double onset_s = 0.0;     // within the trial
  double frequency_hz = 0.0;  // 0: a step
};

// One controller as the report lists it, and its stages (empty: none).
struct ComplianceController {
  std::string key;     // stage name stem: position-x0.25, factory, cerebellar-learnt ...
  std::string label;   // the report's: position x1/4, factory, cerebellar after learning ...
  std::string controller;
  double gain_scale = 0.0;  // position: s; 0 otherwise
  std::vector<RuleGains> gains;  // position: the rule's per joint
  std::string track, contact, circle, eight;
  std::vector<std::string> hold;  // one per held point
};

struct ContactTrials {
  std::uint64_t obstacle = 1, block = 3, guide = 5;
};

struct CompliancePlan {
  Plan plan;
  std::vector<ComplianceController> controllers;
  std::vector<Probe> track_probes, hold_probes;
  std::vector<double> point_times_s;  // circle time of each point (its window's middle); --quick: one
  ContactTrials contact;
  double mae_final_fraction = 0.2;  // the MAE of a stage: the mean over its last 20 % of trials
  double obstacle_at_s = 0.0;       // the circle's fastest point, trial time
};

// Each joint linearised for the gain rule: its SEA, URDF damping and own inertia's range over
// every 10th sample of the circle and the eight (the poses the experiment runs through). Throws
// NoSimulatorError in a build without the simulator (the inertia comes from it).
std::vector<JointPlant> rule_joint_plants(const TaskConfig& circle, const TaskConfig& eight);

// The stages where the cerebellum learns the circle and the eight (the paper's 500 trials) when
// another stage group already runs them (`experiment paper`); empty: the plan adds its own.
struct CerebellarLearning {
  std::string circle, eight;
};

// Throws ConfigError naming the task or arm file on bad input, or a gain the rule refuses.
CompliancePlan make_compliance_plan(const std::string& config_dir, const std::string& out_dir, bool quick,
                                    const CerebellarLearning& reuse = {});

}  // namespace purkinje::app
