// The report's figures, drawn by gnuplot (pngcairo) from the stages' CSV files into
// <out>/results/: learning curves, DCN raster + torques (Figs. 4-6), end-effector paths, the
// unstructured sequence (Fig. 7). Each returns the PNG's name relative to <out> ("results/x.png"),
// or empty when its data is missing or gnuplot failed (then `warnings` says why). Off-RT.
#pragma once

#include <string>
#include <vector>

#include "experiment/plan.hpp"
#include "run/plots.hpp"

namespace purkinje::app {

struct FigureContext {
  std::string out_dir;  // the experiment's folder
  std::size_t samples_per_trial = 1000;
  double period_s = 0.002;
  std::vector<std::string>* warnings = nullptr;
};

// Writes <out>/results/data/<name>.gp (pngcairo, CSV data, a grid, then `script`) and runs it;
// "results/<name>.png" when drawn, else "" and a warning.
std::string render_figure(const FigureContext& c, const std::string& name, const std::string& script);

// Per-joint MAE per trial, cerebellar vs factory and ideal position (stages <stem>-cerebellar, -factory, -position).
std::string plot_learning(const FigureContext& c, const std::string& stem);
// The 600-DCN raster and the cerebellar torques of the stage's three figure trials.
std::string plot_dcn_torques(const FigureContext& c, const Stage& cerebellar);
// Desired path and the last trials' actual end-effector points (x-y plane), both controllers.
std::string plot_paths(const FigureContext& c, const Stage& cerebellar, const Stage& position, const ForwardKinematics& fk);
// MAE per trial through the unstructured sequence, both controllers, phases shaded.
std::string plot_unstructured(const FigureContext& c, const std::vector<Phase>& phases);

}  // namespace purkinje::app
