#include "experiment/figures.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run/child_program.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kJoints = 6;  // s0..w1, the learnt joints

// A file of the experiment's folder as the script names it: relative to the folder, where
// gnuplot runs (child_program.hpp), so the folder's own name never enters the script.
std::string q(const FigureContext& c, const fs::path& p) { return gnuplot_quoted(p.lexically_relative(c.out_dir).string()); }

fs::path results(const FigureContext& c) { return fs::path(c.out_dir) / "results"; }
fs::path stage_file(const FigureContext& c, const std::string& stage, const std::string& file) {
  return fs::path(c.out_dir) / stage / file;
}

}  // namespace

std::string render_figure(const FigureContext& c, const std::string& name, const std::string& script) {
  const fs::path dir = results(c);
  fs::create_directories(dir / "data");
  const fs::path gp = dir / "data" / (name + ".gp");
  const fs::path png = dir / (name + ".png");
  std::ofstream(gp) << "set terminal pngcairo size 1400,1000 noenhanced font ',10'\nset output " << q(c, png)
                    << "\nset datafile separator ','\nset grid\n" << script;
  const std::string log = "results/data/" + name + ".log";
  const bool ok = run_gnuplot(c.out_dir, "results/data/" + name + ".gp", log);
  if (!ok || !fs::exists(png) || fs::file_size(png) == 0) {
    if (c.warnings) c.warnings->push_back(name + ".png: gnuplot failed (see " + log + ")");
    return "";
  }
  return "results/" + name + ".png";
}

namespace {

// 1-based column of `name` in the CSV header; 0 when absent.
std::size_t column_of(const fs::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  std::istringstream cells(header);
  std::size_t i = 1;
  for (std::string cell; std::getline(cells, cell, ','); ++i)
    if (cell == name) return i;
  return 0;
}

bool missing(const FigureContext& c, const fs::path& file, const std::string& what) {
  if (fs::exists(file) && fs::file_size(file) > 0) return false;
  if (c.warnings)
    c.warnings->push_back(what + ": no " + fs::relative(file, c.out_dir).string() + " (the stage failed or did not run)");
  return true;
}

}  // namespace

std::string plot_learning(const FigureContext& c, const std::string& stem) {
  const fs::path cer = stage_file(c, stem + "-cerebellar", "trials.csv");
  const fs::path fac = stage_file(c, stem + "-factory", "trials.csv");
  const fs::path pos = stage_file(c, stem + "-position", "trials.csv");
  if (missing(c, cer, "learning curves of " + stem)) return "";
  const bool have_fac = fs::exists(fac), have_pos = fs::exists(pos);
  // trials.csv's columns by name (its header is the one of trials_csv.hpp).
  const std::size_t same = column_of(cer, "mae_rad"), aligned = column_of(cer, "mae_aligned_rad");
  std::ostringstream g;
  g << "set multiplot layout 4,2 title '" << stem << ": MAE per trial, cerebellar (red), factory (green), ideal position (blue)'\n"
    << "set logscale y\nset xlabel 'trial'\nset ylabel 'MAE (rad)'\n"
    << "set title 'mean over s0..w1'\nplot " << q(c, cer) << " skip 1 using 1:" << aligned
    << " with lines lc 'red' title 'cerebellar, delay-aligned', " << q(c, cer) << " skip 1 using 1:" << same
    << " with lines lc 'orange' title 'cerebellar, same instant'"
    << (have_fac ? ", " + q(c, fac) + " skip 1 using 1:" + std::to_string(same) + " with lines lc 'dark-green' title 'factory, same instant'" : "")
    << (have_pos ? ", " + q(c, pos) + " skip 1 using 1:" + std::to_string(same) + " with lines lc 'blue' title 'ideal position, same instant'" : "")
    << "\n";
  for (std::size_t j = 0; j < kJoints; ++j) {
    const std::string col = std::to_string(column_of(cer, "mae_" + kJointShortNames[j] + "_rad"));
    g << "set title '" << kJointShortNames[j] << " (same instant)'\nplot " << q(c, cer) << " skip 1 using 1:" << col
      << " with lines lc 'red' notitle"
      << (have_fac ? ", " + q(c, fac) + " skip 1 using 1:" + col + " with lines lc 'dark-green' notitle" : "")
      << (have_pos ? ", " + q(c, pos) + " skip 1 using 1:" + col + " with lines lc 'blue' notitle" : "") << "\n";
  }
  g << "unset multiplot\n";
  return render_figure(c, "learning_" + stem, g.str());
}

std::string plot_dcn_torques(const FigureContext& c, const Stage& s) {
  const fs::path raster = stage_file(c, s.name, "dcn_raster.csv");
  const fs::path telemetry = stage_file(c, s.name, "telemetry.csv");
  if (s.figure_trials.size() != 3 || missing(c, raster, "DCN raster of " + s.name) ||
      missing(c, telemetry, "torques of " + s.name))
    return "";
  const std::size_t tau0 = column_of(telemetry, "cmd_tau_s0");
  const std::size_t tick = column_of(telemetry, "tick");
  if (tau0 == 0 || tick == 0) {
    if (c.warnings) c.warnings->push_back(telemetry.string() + ": no tick / cmd_tau_s0 column");
    return "";
  }
  const double n = static_cast<double>(c.samples_per_trial);
  std::ostringstream g;
  g << "set multiplot layout 3,2 title '" << s.name << ": DCN spikes (left) and torque commands (right)'\n"
    << "set xlabel 'time in trial (s)'\nset xrange [0:" << n * c.period_s << "]\n";
  const char* labels[] = {"initial", "intermediate", "final"};
  for (std::size_t w = 0; w < 3; ++w) {
    const std::uint64_t trial = s.figure_trials[w];
    const double start = static_cast<double>(trial) * n;
    g << "set title '" << labels[w] << " (trial " << trial << ")'\nset ylabel 'DCN (per joint: 50 agonist, 50 antagonist)'\n"
      << "plot " << q(c, raster) << " skip 1 using (($2-" << start << ")*" << c.period_s << "):($1==" << w
      << " ? $3 : 1/0) with points pt 7 ps 0.12 lc 'black' notitle\n"
      << "set ylabel 'torque (N m)'\nplot ";
    for (std::size_t j = 0; j < kJoints; ++j)
      g << (j ? ", " : "") << q(c, telemetry) << " skip 1 using (($" << tick << "-" << start << ")*" << c.period_s
        << "):(floor($" << tick << "/" << n << ")==" << trial << " ? $" << tau0 + j << " : 1/0) with lines title '"
        << kJointShortNames[j] << "'";
    g << "\n";
  }
  g << "unset multiplot\n";
  return render_figure(c, "dcn_torques_" + s.task, g.str());
}

std::string plot_paths(const FigureContext& c, const Stage& cer, const Stage& pos, const ForwardKinematics& fk) {
  if (!fk) return "";
  const fs::path data_dir = results(c) / "data";
  fs::create_directories(data_dir);
  std::vector<std::string> panels;
  for (const Stage* s : {&cer, &pos}) {
    const fs::path telemetry = stage_file(c, s->name, "telemetry.csv");
    if (missing(c, telemetry, "paths of " + s->name)) continue;
    std::vector<std::uint64_t> wanted;
    for (std::uint64_t k = s->density_from; k < s->trials; ++k) wanted.push_back(k);
    std::vector<TrialTrace> traces;
    try {
      traces = read_telemetry_traces(telemetry.string(), wanted, c.samples_per_trial, c.period_s, kJointShortNames);
    } catch (const std::exception& e) {
      if (c.warnings) c.warnings->push_back(e.what());
      continue;
    }
    const fs::path actual = data_dir / ("paths_" + s->name + "_actual.dat");
    const fs::path desired = data_dir / ("paths_" + s->name + "_desired.dat");
    std::ofstream a(actual), d(desired);
    a.precision(6);
    d.precision(6);
    for (const TrialTrace& t : traces)
      for (std::size_t k = 0; k < t.time_s.size(); ++k) {
        const auto pa = fk(t.actual_rad[k]);
        a << pa[0] << ',' << pa[1] << '\n';
        if (&t == &traces.back()) {
          const auto pd = fk(t.desired_rad[k]);
          d << pd[0] << ',' << pd[1] << '\n';
        }
      }
    std::ostringstream p;
    p << "set title '" << s->name << ": trials " << s->density_from << "-" << s->trials - 1 << "'\n"
      << "plot " << q(c, actual) << " using 1:2 with points pt 7 ps 0.25 lc rgb '#D0C00000' title 'actual (translucent: denser = darker)', "
      << q(c, desired) << " using 1:2 with lines lw 2 lc 'black' title 'desired'\n";
    panels.push_back(p.str());
  }
  if (panels.empty()) return "";
  std::ostringstream g;
  g << "set multiplot layout 1," << panels.size() << " title 'end effector in the horizontal plane (base frame)'\n"
    << "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n";
  for (const std::string& p : panels) g << p;
  g << "unset multiplot\n";
  return render_figure(c, "paths_" + cer.task, g.str());
}

std::string plot_unstructured(const FigureContext& c, const std::vector<Phase>& phases) {
  const fs::path cer = stage_file(c, "unstructured-cerebellar", "trials.csv");
  const fs::path fac = stage_file(c, "unstructured-factory", "trials.csv");
  const fs::path pos = stage_file(c, "unstructured-position", "trials.csv");
  if (missing(c, cer, "Fig. 7") && missing(c, pos, "Fig. 7")) return "";
  std::ostringstream g;
  int shade = 0;
  for (const Phase& p : phases) {
    if (p.perturbation_yaml.empty()) continue;
    ++shade;
    g << "set object " << shade << " rect from " << p.first << ", graph 0 to " << p.last
      << ", graph 1 fc rgb '#E8E8E8' fs solid noborder behind\n"
      << "set label " << shade << " '" << p.name << "' at " << p.first << ", graph 0.97 rotate by -90 font ',8'\n";
  }
  g << "set title 'unstructured sequence on the learnt circle (Fig. 7)'\nset xlabel 'trial'\nset ylabel 'MAE (rad)'\n"
    << "set logscale y\nset key bottom left opaque box\nplot ";
  bool first = true;
  if (fs::exists(cer)) {
    g << q(c, cer) << " skip 1 using 1:" << column_of(cer, "mae_aligned_rad") << " with linespoints pt 7 ps 0.4 lc 'red' title 'cerebellar (delay-aligned)'";
    first = false;
  }
  if (fs::exists(fac)) {
    g << (first ? "" : ", ") << q(c, fac) << " skip 1 using 1:" << column_of(fac, "mae_rad") << " with linespoints pt 7 ps 0.4 lc 'dark-green' title 'factory (same instant)'";
    first = false;
  }
  if (fs::exists(pos))
    g << (first ? "" : ", ") << q(c, pos) << " skip 1 using 1:" << column_of(pos, "mae_rad") << " with linespoints pt 7 ps 0.4 lc 'blue' title 'ideal position (same instant)'";
  g << "\n";
  return render_figure(c, "unstructured", g.str());
}

}  // namespace purkinje::app
