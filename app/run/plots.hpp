// PNG plots of a run with gnuplot (pngcairo), from trials.csv and the telemetry: the MAE
// per trial, desired vs actual per joint, and the end-effector path in the x-y plane.
// Off-RT, after the run. A missing gnuplot is a warning, never an error (child_program.hpp runs it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/types/joint_types.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje::app {

// One trial of telemetry, as the plots need it.
struct TrialTrace {
  std::uint64_t trial = 0;
  std::vector<double> time_s;  // within the trial
  std::vector<JointVector> desired_rad, actual_rad;
};

// The rows of the given trials from telemetry.csv (columns tick, q_<joint>, q_des_<joint>), for
// every joint named (up to kMaxJoints).
// Throws ResourceError naming the file on a missing column.
std::vector<TrialTrace> read_telemetry_traces(const std::string& csv_path, const std::vector<std::uint64_t>& trials,
                                              std::size_t samples_per_trial, double period_s,
                                              const std::vector<std::string>& joint_names);

// Writes mae.png and, given traces (first, last), joints_first.png, joints_last.png and
// ee_path.png (only given fk) into `out_dir`, from its trials.csv and the traces, with the data
// (plot_*.dat) and the script (plots.gp, its paths relative to the folder) beside them. Returns
// the PNGs written; failures are reported in `warning` (empty when all went well).
std::vector<std::string> make_plots(const std::string& out_dir, const std::vector<TrialTrace>& traces,
                                    const ForwardKinematics& fk, const std::vector<std::string>& joint_names,
                                    std::string& warning);

}  // namespace purkinje::app
