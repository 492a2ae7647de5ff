#include "experiment/sweep_report.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "experiment/stage_csv.hpp"
#include "run/child_program.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

struct PointResult {
  MeanSd mae, aligned;           // over the seeds of the point's final-window means
  std::vector<std::string> failed;  // stages without a full final window
};

std::string fixed(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", x);
  return text;
}

PointResult point_result(const SweepPlan& sp, const std::vector<StageOutcome>& outcomes, const std::string& out_dir,
                         std::size_t point) {
  PointResult r;
  std::vector<double> mae, aligned;
  const std::uint64_t window = sp.plan.final_window_trials;
  for (std::size_t k = 0; k < sp.seeds.size(); ++k) {
    const std::size_t i = sp.stage_of(point, k);
    const Stage& s = sp.plan.stages[i];
    const CsvColumns csv((fs::path(out_dir) / s.name / "trials.csv").string());
    if (!outcomes[i].ok || csv.rows() < s.trials) {
      r.failed.push_back(s.name);
      continue;
    }
    mae.push_back(mean_sd(csv.column("mae_rad"), s.trials - window, s.trials).mean);
    aligned.push_back(mean_sd(csv.column("mae_aligned_rad"), s.trials - window, s.trials).mean);
  }
  r.mae = mean_sd(mae, 0, mae.size());
  r.aligned = mean_sd(aligned, 0, aligned.size());
  return r;
}

// A file-name-safe form of a key: controllers.cerebellar.ltd_alpha -> controllers-cerebellar-ltd_alpha.
std::string file_name_of(const std::string& key) {
  std::string s = key;
  for (char& c : s)
    if (c == '.' || c == '/') c = '-';
  return s;
}

// The points by the values of every parameter but `k`: one line of the figure each, in point order.
std::map<std::vector<std::size_t>, std::vector<std::size_t>> lines_of_parameter(const SweepPlan& sp, std::size_t k) {
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> lines;
  for (std::size_t i = 0; i < sp.points.size(); ++i) {
    std::vector<std::size_t> others = sp.points[i].value_of;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
    lines[others].push_back(i);
  }
  return lines;
}

// "key=value, ..." of the parameters but `k` at point i.
std::string others_label(const SweepPlan& sp, std::size_t k, std::size_t i) {
  std::string s;
  for (std::size_t j = 0; j < sp.sweep.parameters.size(); ++j)
    if (j != k) s += (s.empty() ? "" : ", ") + sp.sweep.parameters[j].key + "=" + sp.sweep.parameters[j].labels[sp.points[i].value_of[j]];
  return s;
}

// results/<key>.png: the final MAE (mean +- sd over seeds) against the parameter's values, one
// line per combination of the others' values; the values placed by index and named on the axis.
std::string plot_parameter(const SweepPlan& sp, const std::vector<PointResult>& results, std::size_t k,
                           const std::string& out_dir, std::vector<std::string>& warnings) {
  const SweepParameter& p = sp.sweep.parameters[k];
  const std::string name = file_name_of(p.key);
  const fs::path data = fs::path(out_dir) / "results" / "data";
  fs::create_directories(data);
  std::ofstream dat(data / (name + ".dat"));
  dat << "# value_index value mae_mean_rad mae_sd_rad, one block per combination of the other parameters\n";
  std::vector<std::string> titles;
  for (const auto& [others, points] : lines_of_parameter(sp, k)) {
    if (!titles.empty()) dat << "\n\n";
    titles.push_back(others_label(sp, k, points.front()));
    for (std::size_t i : points)
      if (results[i].mae.n > 0)
        dat << sp.points[i].value_of[k] << " \"" << p.labels[sp.points[i].value_of[k]] << "\" " << results[i].mae.mean << ' '
            << results[i].mae.sd << '\n';
  }
  dat.close();
  std::ofstream gp(data / (name + ".gp"));
  gp << "set terminal pngcairo size 900,600 noenhanced font ',10'\nset output " << gnuplot_quoted("results/" + name + ".png")
     << "\nset grid\nset xlabel " << gnuplot_quoted(p.key) << "\nset ylabel 'final-window MAE (rad), mean +- sd over seeds'\n"
     << "set title " << gnuplot_quoted("sweep: final MAE against " + p.key) << "\nset offsets 0.2, 0.2, 0, 0\n"
     << (titles.size() == 1 ? "set key off\n" : "set key outside below\n") << "plot ";
  for (std::size_t t = 0; t < titles.size(); ++t)
    gp << (t ? ", " : "") << gnuplot_quoted("results/data/" + name + ".dat") << " index " << t
       << " using 1:3:4:xtic(2) with yerrorlines pointtype 7 title " << gnuplot_quoted(titles[t]);
  gp << "\n";
  gp.close();
  const std::string log = "results/data/" + name + ".log";
  if (!run_gnuplot(out_dir, "results/data/" + name + ".gp", log)) {
    warnings.push_back("results/" + name + ".png: gnuplot failed (see " + log + ")");
    return "";
  }
  return "results/" + name + ".png";
}

void write_csv(const SweepPlan& sp, const std::vector<PointResult>& results, const std::string& out_dir) {
  std::ofstream csv((fs::path(out_dir) / "sweep.csv").string());
  csv << "point";
  for (const SweepParameter& p : sp.sweep.parameters) csv << ',' << p.key;
  csv << ",seeds,final_mae_mean_rad,final_mae_sd_rad,final_mae_aligned_mean_rad,final_mae_aligned_sd_rad\n";
  for (std::size_t i = 0; i < sp.points.size(); ++i) {
    csv << i;
    for (std::size_t k = 0; k < sp.sweep.parameters.size(); ++k) {
      const std::string& label = sp.sweep.parameters[k].labels[sp.points[i].value_of[k]];
      csv << ',' << (label.find_first_of(", \"") != std::string::npos ? "\"" + label + "\"" : label);
    }
    const PointResult& r = results[i];
    csv << ',' << r.mae.n << ',' << fixed(r.mae.mean) << ',' << fixed(r.mae.sd) << ',' << fixed(r.aligned.mean) << ','
        << fixed(r.aligned.sd) << '\n';
  }
}

}  // namespace

std::vector<std::string> write_sweep_report(const SweepPlan& sp, const std::vector<StageOutcome>& outcomes,
                                            const std::string& out_dir, const std::string& command, double wall_s) {
  std::vector<std::string> warnings;
  std::vector<PointResult> results;
  for (std::size_t i = 0; i < sp.points.size(); ++i) results.push_back(point_result(sp, outcomes, out_dir, i));
  write_csv(sp, results, out_dir);
  std::ofstream md((fs::path(out_dir) / "SWEEP.md").string());
  md << "# Sweep: " << fs::path(sp.sweep.file).filename().string() << "\n\n`" << command << "`, " << sp.plan.stages.size()
     << " stages in " << static_cast<long>(wall_s) << " s. Task " << sp.sweep.task_file << ", " << sp.sweep.trials
     << " trials per stage; the final-window MAE is the mean of each stage's last " << sp.plan.final_window_trials
     << " trials, then mean and sd over the seeds (same instant; delay-aligned, as the paper scores the cerebellum).\n\n|";
  for (const SweepParameter& p : sp.sweep.parameters) md << " `" << p.key << "` |";
  md << " seeds | final MAE (rad) | sd | aligned MAE (rad) | sd |\n|";
  for (std::size_t k = 0; k < sp.sweep.parameters.size() + 5; ++k) md << "---|";
  md << "\n";
  for (std::size_t i = 0; i < sp.points.size(); ++i) {
    md << "|";
    for (std::size_t k = 0; k < sp.sweep.parameters.size(); ++k)
      md << ' ' << sp.sweep.parameters[k].labels[sp.points[i].value_of[k]] << " |";
    const PointResult& r = results[i];
    md << ' ' << r.mae.n << " | " << fixed(r.mae.mean) << " | " << fixed(r.mae.sd) << " | " << fixed(r.aligned.mean) << " | "
       << fixed(r.aligned.sd) << " |\n";
    for (const std::string& s : r.failed) warnings.push_back("stage " + s + ": no full final window (failed or not run); its point leaves it out");
  }
  if (!gnuplot_available() && !sp.sweep.parameters.empty()) warnings.push_back("gnuplot not found: no figures");
  else
    for (std::size_t k = 0; k < sp.sweep.parameters.size(); ++k)
      if (const std::string png = plot_parameter(sp, results, k, out_dir, warnings); !png.empty())
        md << "\n![" << sp.sweep.parameters[k].key << "](" << png << ")\n";
  for (const std::string& w : warnings) md << "\n- " << w;
  md << "\n";
  return warnings;
}

}  // namespace purkinje::app
