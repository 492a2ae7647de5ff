#include "run/plots.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "purkinje/types/error.hpp"
#include "run/child_program.hpp"

namespace purkinje::app {

namespace {

constexpr std::size_t kPlottedJoints = 6;  // s0..w1, the paper's joints

std::string quoted(const std::string& name) { return gnuplot_quoted(name); }

void write_trace_data(const std::string& path, const TrialTrace& t, const ForwardKinematics& fk) {
  std::ofstream out(path);
  out << "# time_s";
  for (std::size_t j = 0; j < kPlottedJoints; ++j) out << " des_" << j << " act_" << j;
  if (fk) out << " ee_des_x ee_des_y ee_des_z ee_act_x ee_act_y ee_act_z";
  out << '\n';
  out.precision(9);
  for (std::size_t k = 0; k < t.time_s.size(); ++k) {
    out << t.time_s[k];
    for (std::size_t j = 0; j < kPlottedJoints; ++j) out << ' ' << t.desired_rad[k][j] << ' ' << t.actual_rad[k][j];
    if (fk) {
      const auto d = fk(t.desired_rad[k]);
      const auto a = fk(t.actual_rad[k]);
      out << ' ' << d[0] << ' ' << d[1] << ' ' << d[2] << ' ' << a[0] << ' ' << a[1] << ' ' << a[2];
    }
    out << '\n';
  }
}

std::string joints_plot(const std::string& png, const std::string& data, const TrialTrace& t,
                        const std::vector<std::string>& names) {
  std::ostringstream g;
  g << "set output " << quoted(png) << "\n"
    << "set multiplot layout 3,2 title 'trial " << t.trial << ": desired vs actual'\n";
  for (std::size_t j = 0; j < kPlottedJoints; ++j) {
    g << "set title '" << (j < names.size() ? names[j] : std::to_string(j)) << "'\n"
      << "set xlabel 'time (s)'\nset ylabel 'rad'\n"
      << "plot " << quoted(data) << " using 1:" << 2 + 2 * j << " with lines lw 2 title 'desired', '' using 1:"
      << 3 + 2 * j << " with lines lw 1 title 'actual'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

std::vector<TrialTrace> read_telemetry_traces(const std::string& csv_path, const std::vector<std::uint64_t>& trials,
                                              std::size_t samples_per_trial, double period_s,
                                              const std::vector<std::string>& joint_names) {
  std::ifstream in(csv_path);
  if (!in) throw ResourceError(csv_path + ": cannot open the telemetry");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> column;
  {
    std::istringstream header(line);
    std::string name;
    for (std::size_t i = 0; std::getline(header, name, ','); ++i) column[name] = i;
  }
  const auto index_of = [&](const std::string& name) {
    auto it = column.find(name);
    if (it == column.end()) throw ResourceError(csv_path + ": no column '" + name + "' in the header");
    return it->second;
  };
  const std::size_t tick_col = index_of("tick");
  std::vector<std::size_t> q_col, des_col;
  // Every named joint (not only the plotted ones): the end-effector path needs the wrist too.
  for (std::size_t j = 0; j < kMaxJoints && j < joint_names.size(); ++j) {
    q_col.push_back(index_of("q_" + joint_names[j]));
    des_col.push_back(index_of("q_des_" + joint_names[j]));
  }

  std::vector<TrialTrace> traces(trials.size());
  std::map<std::uint64_t, std::size_t> slot;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    traces[i].trial = trials[i];
    slot.emplace(trials[i], i);
  }
  std::vector<double> fields;
  while (std::getline(in, line)) {
    // The tick leads each row: skip the other trials' rows without parsing them.
    if (tick_col == 0 && slot.count(std::strtoull(line.c_str(), nullptr, 10) / samples_per_trial) == 0) continue;
    fields.clear();
    std::istringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) fields.push_back(std::strtod(cell.c_str(), nullptr));
    if (fields.size() <= tick_col) continue;
    const auto row_tick = static_cast<std::uint64_t>(fields[tick_col]);
    const auto it = slot.find(row_tick / samples_per_trial);
    if (it == slot.end()) continue;
    TrialTrace& t = traces[it->second];
    JointVector q{}, des{};
    for (std::size_t j = 0; j < q_col.size(); ++j) {
      q[j] = fields.at(q_col[j]);
      des[j] = fields.at(des_col[j]);
    }
    t.time_s.push_back(static_cast<double>(row_tick % samples_per_trial) * period_s);
    t.actual_rad.push_back(q);
    t.desired_rad.push_back(des);
  }
  return traces;
}

std::vector<std::string> make_plots(const std::string& out_dir, const std::vector<TrialTrace>& traces,
                                    const ForwardKinematics& fk, const std::vector<std::string>& joint_names,
                                    std::string& warning) {
  namespace fs = std::filesystem;
  const fs::path dir(out_dir);
  std::vector<std::string> pngs = {"mae.png"};
  std::ostringstream g;
  g << "# Written by purkinje run; re-run in this folder with: gnuplot plots.gp\n"
    << "set terminal pngcairo size 1200,900 noenhanced\n"
    << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
    << "set output " << quoted("mae.png") << "\n"
    << "set title 'MAE per trial (mean over s0..w1)'\nset xlabel 'trial'\nset ylabel 'MAE (rad)'\n"
    << "set logscale y\n"
    << "plot " << quoted("trials.csv") << " using 1:4 with linespoints title 'same instant', '' using 1:5 with "
    << "linespoints title 'delay-aligned'\n"
    << "unset logscale y\nset datafile separator whitespace\nset key noautotitle\n";

  const TrialTrace* first = traces.size() >= 1 && !traces.front().time_s.empty() ? &traces.front() : nullptr;
  const TrialTrace* last = traces.size() >= 2 && !traces.back().time_s.empty() ? &traces.back() : first;
  const std::string first_data = "plot_first_trial.dat", last_data = "plot_last_trial.dat";
  if (first != nullptr) {
    write_trace_data((dir / first_data).string(), *first, fk);
    write_trace_data((dir / last_data).string(), *last, fk);
    g << joints_plot("joints_first.png", first_data, *first, joint_names)
      << joints_plot("joints_last.png", last_data, *last, joint_names);
    pngs.push_back("joints_first.png");
    pngs.push_back("joints_last.png");
  }
  if (first != nullptr && fk) {
    const std::size_t ee = 1 + 2 * kPlottedJoints;  // column of ee_des_x
    g << "set terminal pngcairo size 900,900 noenhanced\n"
      << "set output " << quoted("ee_path.png") << "\n"
      << "set title 'end effector, horizontal plane'\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\n"
      << "plot " << quoted(first_data) << " using " << ee + 1 << ":" << ee + 2 << " with lines lw 3 lc 'black' "
      << "title 'desired (trial " << first->trial << ")', "
      << quoted(last_data) << " using " << ee + 1 << ":" << ee + 2 << " with lines lw 2 dt 2 lc 'gray' "
      << "title 'desired (trial " << last->trial << ")', "
      << quoted(first_data) << " using " << ee + 4 << ":" << ee + 5 << " with lines lc 'red' "
      << "title 'actual (trial " << first->trial << ")', "
      << quoted(last_data) << " using " << ee + 4 << ":" << ee + 5 << " with lines lc 'blue' "
      << "title 'actual (trial " << last->trial << ")'\n";
    pngs.push_back("ee_path.png");
  }

  std::ofstream((dir / "plots.gp").string()) << g.str();
  // Every path in the script is relative to the run's folder, where gnuplot runs.
  const bool ok = run_gnuplot(out_dir, "plots.gp", "plots.log");
  if (!ok) warning = "gnuplot failed (see " + (dir / "plots.log").string() + ")";
  std::vector<std::string> written;
  for (const std::string& p : pngs)
    if (fs::exists(dir / p) && fs::file_size(dir / p) > 0) written.push_back((dir / p).string());
  if (ok) fs::remove(dir / "plots.log");
  return written;
}

}  // namespace purkinje::app
