#include "experiment/report.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/task_config.hpp"
#include "experiment/compliance_report.hpp"
#include "experiment/figures.hpp"
#include "experiment/stage_csv.hpp"
#include "run/child_program.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje::app {

std::string fmt(const MeanSd& m) {
  if (m.n == 0) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f ± %.4f", m.mean, m.sd);
  return buf;
}

std::string fmt1(double x, const char* f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

namespace {

namespace fs = std::filesystem;

// The paper's figures (real Baxter; its Tables III and IV):
// cerebellar MAE per window, and the factory position control's.
struct PaperRow {
  const char* task;
  std::array<const char*, 3> cerebellar;
  const char* factory;
};
constexpr PaperRow kPaper[] = {
    {"circle", {"0.115 ± 0.055", "0.036 ± 0.013", "0.019 ± 0.003"}, "0.077 ± 0.0004"},
    {"eight", {"0.111 ± 0.034", "0.046 ± 0.013", "0.017 ± 0.003"}, "0.063 ± 0.0003"},
    {"target_reaching", {"0.155 ± 0.050", "0.043 ± 0.024", "0.019 ± 0.006"}, "0.026 ± 0.006"},
};

const PaperRow* paper_row(const std::string& task) {
  for (const PaperRow& r : kPaper)
    if (task == r.task) return &r;
  return nullptr;
}

CsvColumns trials_of(const std::string& out_dir, const std::string& stage) {
  return CsvColumns((fs::path(out_dir) / stage / "trials.csv").string());
}

// Table III / IV rows of one task: per window, the cerebellum and the factory control with both MAE
// definitions, and ideal position control.
void learning_table(std::ostream& md, const std::string& out_dir, const std::string& task, std::uint64_t trials) {
  const CsvColumns cer = trials_of(out_dir, task + "-cerebellar");
  const CsvColumns fac = trials_of(out_dir, task + "-factory");
  const CsvColumns pos = trials_of(out_dir, task + "-position");
  const PaperRow* paper = paper_row(task);
  const std::vector<TrialWindow> windows = Plan::windows(task, trials);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const TrialWindow& w = windows[i];
    md << "| " << task << " | " << w.label << " (trials " << w.first << "-" << w.last << ") | "
       << fmt(mean_sd(cer.column("mae_aligned_rad"), w.first, w.last)) << " | "
       << fmt(mean_sd(cer.column("mae_rad"), w.first, w.last)) << " | " << (paper ? paper->cerebellar[i] : "-") << " | "
       << fmt(mean_sd(fac.column("mae_rad"), w.first, w.last)) << " | "
       << fmt(mean_sd(fac.column("mae_aligned_rad"), w.first, w.last)) << " | " << (paper ? paper->factory : "-")
       << " | " << fmt(mean_sd(pos.column("mae_rad"), w.first, w.last)) << " |\n";
  }
}

void learning_header(std::ostream& md) {
  md << "| task | trials | cerebellar, delay-aligned (ours) | cerebellar, same instant (ours) | cerebellar (paper) "
        "| factory, same instant (ours) | factory, delay-aligned (ours) | factory (paper) "
        "| ideal position control, same instant (ours) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
}

std::string image(const std::string& png, const std::string& alt) {
  return png.empty() ? "*(" + alt + ": not drawn, see the warnings at the end)*\n\n" : "![" + alt + "](" + png + ")\n\n";
}

const StageOutcome* outcome_of(const std::vector<StageOutcome>& outcomes, const std::string& name) {
  for (const StageOutcome& o : outcomes)
    if (o.name == name) return &o;
  return nullptr;
}

// One sentence per task comparing our final figures with the paper's.
void comparison(std::ostream& md, const std::string& out_dir, const std::string& task, std::uint64_t trials) {
  const PaperRow* paper = paper_row(task);
  if (paper == nullptr) return;
  const TrialWindow w = Plan::windows(task, trials).back();
  const MeanSd cer = mean_sd(trials_of(out_dir, task + "-cerebellar").column("mae_aligned_rad"), w.first, w.last);
  const MeanSd fac = mean_sd(trials_of(out_dir, task + "-factory").column("mae_rad"), w.first, w.last);
  const MeanSd pos = mean_sd(trials_of(out_dir, task + "-position").column("mae_rad"), w.first, w.last);
  if (cer.n == 0 || fac.n == 0) return;
  const double paper_cer = std::atof(paper->cerebellar[2]), paper_fac = std::atof(paper->factory);
  md << "- **" << task << "**, final window: cerebellar " << fmt1(cer.mean, "%.4f") << " rad (paper " << paper_cer
     << ", ours x" << fmt1(cer.mean / paper_cer, "%.2f") << "), factory control " << fmt1(fac.mean, "%.4f")
     << " rad (paper " << paper_fac << ", ours x" << fmt1(fac.mean / paper_fac, "%.2f") << "): the "
     << (cer.mean < fac.mean ? "cerebellum is the more accurate, as in the paper"
                             : "factory control is the more accurate, unlike the paper")
     << "; ideal position control " << (pos.n ? fmt1(pos.mean, "%.4f") : std::string("n/a")) << " rad.\n";
}

// What every section of the report reads.
struct ReportInput {
  const Plan& plan;
  const std::vector<StageOutcome>& outcomes;
  const std::string& out_dir;
  const ReportRun& run;
  bool plots = false;
  FigureContext fig;
  ForwardKinematics fk;

  const Stage* stage(const std::string& name) const { return plan.find(name); }
  std::uint64_t trials_of_stage(const std::string& name) const { return stage(name) ? stage(name)->trials : 0; }
};

void write_intro(std::ostream& md, const ReportInput& r) {
  md << "# Results: Abadía et al., \"On robot compliance: a cerebellar control approach\", Sec. III, on the simulated arm\n\n"
     << "Generated by `" << r.run.command << "` (" << (r.plan.quick ? "**--quick: a pipeline check with few trials and a "
                                                                   "reduced network, not the paper's experiment**"
                                                                 : "the full experiment")
     << ") in " << fmt1(r.run.wall_s, "%.0f") << " s wall time on this machine. Every number below is computed from the "
     << "stages' own `trials.csv` / `forces.csv`; every figure is drawn by gnuplot from those files and the telemetry "
        "(the scripts and their data are in the run folder's `results/data/`; each stage's generated `task.yaml`, "
        "`run.log` and CSV files in its own folder).\n\n"
     << "Both MAE definitions are given: *same instant* compares each actual position with the desired one at that "
        "tick (the paper's position-control MAE); *delay-aligned* compares it with the desired position one efferent "
        "delay (50 ms) earlier (the paper's cerebellar MAE). Mean ± sd are over the trials of the window (sample sd, n-1). "
        "The paper's position-control figure is one value for the whole run; ours is per window.\n\n";
}

void write_tables(std::ostream& md, const ReportInput& r) {
  md << "\n## Table III: circle and eight (MAE, rad)\n\n";
  learning_header(md);
  for (const char* task : {"circle", "eight"}) learning_table(md, r.out_dir, task, r.trials_of_stage(std::string(task) + "-cerebellar"));
  md << "\n## Table IV: target reaching (MAE, rad)\n\n";
  learning_header(md);
  learning_table(md, r.out_dir, "target_reaching", r.trials_of_stage("target_reaching-cerebellar"));

  md << "\n## Where our figures differ from the paper's, and why\n\n";
  for (const char* task : {"circle", "eight", "target_reaching"})
    comparison(md, r.out_dir, task, r.trials_of_stage(std::string(task) + "-cerebellar"));
  md << "\nThe arm is a simulation, not the real Baxter: a rigid-body model from the URDF with a series spring per "
        "joint, URDF link damping only (no friction, stiction, backlash, cable drag or sensor noise), and an exact, "
        "known gravity model. The cerebellum learns all the torque itself, gravity included, as in the paper. Two "
        "position controls run beside it, both a joint PID at 1 kHz plus the model's exact gravity compensation with "
        "`sim::default_position_gains` (the most damped stable gains on the springs; the maker's Gazebo gains are "
        "unstable on them). *Ideal position control* (`position`) streams the desired positions to it: with an exact "
        "gravity model and no friction it tracks far better than Baxter's factory controller did. *Factory* "
        "(`factory`) is our model of that controller: the same PID behind a first-order lag of 0.19 s on the command, "
        "the one constant that reproduces the paper's circle figure and, not fitted on them, predicts its eight and "
        "target figures within 10 % (docs/factory-baseline.md). Nothing is tuned per task: every stage runs the task "
        "files of `config/tasks/` with the paper's parameters (generated `task.yaml` beside each stage's CSV files).\n\n";
}

void write_figures(std::ostream& md, const ReportInput& r) {
  md << "## Learning curves per joint\n\n";
  if (r.plots)
    for (const char* task : {"circle", "eight", "target_reaching"}) md << image(plot_learning(r.fig, task), std::string(task) + " learning curves");

  md << "## DCN activity and torques at the initial, intermediate and final stages (Figs. 4-6)\n\n"
     << "Left: every spike of the " << "DCN" << " (per joint 50 agonist then 50 antagonist cells, joints s0..w1 bottom "
        "to top); right: the cerebellar torque commands of the same trial.\n\n";
  if (r.plots)
    for (const char* task : {"circle", "eight", "target_reaching"})
      if (const Stage* s = r.stage(std::string(task) + "-cerebellar")) md << image(plot_dcn_torques(r.fig, *s), std::string(task) + " DCN raster and torques");

  md << "## End-effector paths in the horizontal plane\n\n"
     << "The last trials of each stage as translucent points (where they pile up, the path is dark), with the desired path.\n\n";
  if (r.plots)
    for (const char* task : {"circle", "eight", "target_reaching"}) {
      const Stage* c = r.stage(std::string(task) + "-cerebellar");
      const Stage* p = r.stage(std::string(task) + "-factory");
      if (c && p) md << image(plot_paths(r.fig, *c, *p, r.fk), std::string(task) + " paths");
    }
}

void write_unstructured(std::ostream& md, const ReportInput& r) {
  md << "## Fig. 7: the unstructured sequence on the learnt circle\n\n"
     << "The cerebellar stage starts from the circle stage's learnt weights (`weights_in`) and keeps learning; the "
        "factory and ideal position stages run the same schedule. Perturbations (task file: `unstructured-*/task.yaml`): a 0.5 kg "
        "payload on a 0.3 m rod (a conical pendulum), an elastic band (50 N/m, 0.1 m rest length) tied 0.3 m below "
        "the circle's centre, a one-finger push (5 N outward for 0.3 s), a person guiding the end effector by hand "
        "(a 200 N/m, 10 N s/m grip whose hand moves along the chord from the desired point at 0.5 s to the one at 1.5 s), "
        "and a person standing in the path (a 5000 N/m wall 25 mm inside the circle).\n\n";
  if (r.plots) md << image(plot_unstructured(r.fig, r.plan.phases), "Fig. 7");
  const CsvColumns ucer = trials_of(r.out_dir, "unstructured-cerebellar");
  const CsvColumns ufac = trials_of(r.out_dir, "unstructured-factory");
  const CsvColumns upos = trials_of(r.out_dir, "unstructured-position");
  md << "| phase | trials | cerebellar, delay-aligned | factory, same instant | ideal position, same instant |\n"
        "|---|---|---|---|---|\n";
  for (const Phase& p : r.plan.phases)
    md << "| " << p.name << " | " << p.first << "-" << p.last << " | " << fmt(mean_sd(ucer.column("mae_aligned_rad"), p.first, p.last))
       << " | " << fmt(mean_sd(ufac.column("mae_rad"), p.first, p.last)) << " | "
       << fmt(mean_sd(upos.column("mae_rad"), p.first, p.last)) << " |\n";
}

void write_forces(std::ostream& md, const ReportInput& r) {
  md << "\n## Interaction forces: cerebellar vs position controls\n\n"
     << "What the paper could only describe: the force on the end effector, sampled every 2 ms. Peak: the largest "
        "over the phase's trials; mean: over the samples where the force acts, averaged over the phase's trials; "
        "time: how long per trial it acts. The push is a prescribed force (the same for both controllers: its "
        "effect is the MAE above); the guide's and the block's forces are what the arm answers with. The wall pushes "
        "with k depth + b approach speed, so an arm that reaches it faster has a higher peak for the same depth.\n\n"
     << "| interaction | controller | peak abs(F) (N) | mean abs(F) while acting (N) | time acting per trial (s) |\n|---|---|---|---|---|\n";
  for (const char* kind : {"push", "guide", "block"}) {
    for (const char* c : {"cerebellar", "factory", "position"}) {
      const CsvColumns f((fs::path(r.out_dir) / (std::string("unstructured-") + c) / "forces.csv").string());
      const std::string k = kind;
      const Phase* phase = nullptr;
      for (const Phase& p : r.plan.phases)
        if (p.perturbation_yaml.rfind("type: " + k, 0) == 0) phase = &p;
      if (phase == nullptr) continue;
      const std::vector<double>& peak = f.column(k + "_peak_n");
      double max_peak = 0.0;
      for (std::uint64_t i = phase->first; i < std::min<std::uint64_t>(phase->last, peak.size()); ++i)
        max_peak = std::max(max_peak, peak[i]);
      const MeanSd mean = mean_sd(f.column(k + "_mean_n"), phase->first, phase->last);
      const MeanSd time = mean_sd(f.column(k + "_s"), phase->first, phase->last);
      md << "| " << phase->name << " | " << c << " | " << (peak.size() > phase->first ? fmt1(max_peak) : "n/a") << " | "
         << fmt(mean) << " | " << fmt(time) << " |\n";
    }
  }
}

void write_unseen(std::ostream& md, const ReportInput& r) {
  md << "\n## A trajectory the network never saw\n\n"
     << "`config/trajectories/unseen_lissajous_*.txt` (formula and limits in `config/trajectories/README.md`), task "
        "`config/tasks/unseen.yaml`, learnt from scratch with the same parameters.\n\n";
  learning_header(md);
  learning_table(md, r.out_dir, "unseen", r.trials_of_stage("unseen-cerebellar"));
  md << "\n";
  if (r.plots) md << image(plot_learning(r.fig, "unseen"), "unseen trajectory learning curves");
  if (r.plots)
    if (const Stage* c = r.stage("unseen-cerebellar"))
      if (const Stage* p = r.stage("unseen-factory")) md << image(plot_paths(r.fig, *c, *p, r.fk), "unseen trajectory paths");
}

void write_sensitivity(std::ostream& md, const ReportInput& r) {
  md << "## Sensitivity: final MAE vs spring stiffness and sensorimotor delay (circle)\n\n"
     << r.plan.sensitivity_trials << " trials per point; the final MAE is the mean ± sd of trials "
     << r.plan.sensitivity_trials - r.plan.final_window_trials << "-" << r.plan.sensitivity_trials
     << ". The 1x and 50 ms points are the circle stages' same trials (a run is deterministic: its first "
     << r.plan.sensitivity_trials << " trials do not depend on how many follow). A delay point changes the afferent and "
        "the efferent delay alike, and its delay-aligned MAE uses that delay.\n\n"
     << "| point | stage | cerebellar, delay-aligned | factory, same instant | ideal position, same instant |\n"
        "|---|---|---|---|---|\n";
  const std::uint64_t f0 = r.plan.sensitivity_trials - r.plan.final_window_trials, f1 = r.plan.sensitivity_trials;
  // `point` names the stages: <point>-cerebellar, <point>-factory, <point>-position (empty: none run).
  const auto sens_row = [&](const std::string& label, const std::string& cer, const std::string& point) {
    const auto baseline = [&](const char* c) {
      return point.empty() ? std::string("-") : fmt(mean_sd(trials_of(r.out_dir, point + "-" + c).column("mae_rad"), f0, f1));
    };
    md << "| " << label << " | " << cer << " | " << fmt(mean_sd(trials_of(r.out_dir, cer).column("mae_aligned_rad"), f0, f1))
       << " | " << baseline("factory") << " | " << baseline("position") << " |\n";
  };
  sens_row("stiffness 0.5x", "stiffness-0.5x-cerebellar", "stiffness-0.5x");
  sens_row("stiffness 1x", "circle-cerebellar", "circle");
  sens_row("stiffness 2x", "stiffness-2x-cerebellar", "stiffness-2x");
  sens_row("delay 20 ms", "delay-20ms-cerebellar", "");
  sens_row("delay 50 ms", "circle-cerebellar", "");
  sens_row("delay 100 ms", "delay-100ms-cerebellar", "");
}

}  // namespace

void write_stages(std::ostream& md, const Plan& plan, const std::vector<StageOutcome>& outcomes,
                  const std::string& out_dir) {
  md << "## Stages\n\n| stage | controller | trials | wall time (s) | status |\n|---|---|---|---|---|\n";
  for (const Stage& s : plan.stages) {
    const StageOutcome* o = outcome_of(outcomes, s.name);
    const CsvColumns t = trials_of(out_dir, s.name);
    md << "| " << s.name << " | " << s.controller << " | " << t.rows() << "/" << s.trials << " | "
       << (o ? fmt1(o->wall_s, "%.0f") : "-") << " | "
       << (o == nullptr ? "-" : o->ok ? "ok" : "FAILED: " + o->why + " (log: " + s.name + "/run.log)") << " |\n";
  }
}

void write_warnings(std::ostream& md, const std::vector<StageOutcome>& outcomes, std::vector<std::string>& warnings) {
  md << "\n## Warnings\n\n";
  for (const StageOutcome& o : outcomes)
    if (!o.ok) warnings.push_back("stage " + o.name + ": " + o.why + " (log: " + o.name + "/run.log)");
  if (warnings.empty()) md << "None.\n";
  for (const std::string& w : warnings) md << "- " << w << "\n";
}

// The compliance stage group's sections, as `experiment compliance` writes them (docs/compliance.md).
static void write_compliance(std::ostream& md, const ReportInput& r, std::vector<std::string>& warnings) {
  if (!r.plan.compliance) return;
  md << "\n## Compliance\n\nStiffness, contact force against ISO/TS 15066 and the accuracy-compliance frontier per "
        "controller: the rules in docs/compliance.md, the same stages as `purkinje experiment compliance"
     << (r.plan.quick ? " --quick" : "") << "` (the learnt cerebellum: the circle-cerebellar and eight-cerebellar "
        "stages above).\n";
  write_compliance_sections(md, *r.plan.compliance, r.out_dir, warnings, "###");
}

std::vector<std::string> write_report(const Plan& plan, const std::vector<StageOutcome>& outcomes,
                                      const std::string& out_dir, const ReportRun& run) {
  std::vector<std::string> warnings;
  ReportInput r{plan, outcomes, out_dir, run, gnuplot_available(), FigureContext{out_dir, 1000, 0.002, &warnings}, {}};
  if (!r.plots) warnings.push_back("gnuplot not found (Debian: gnuplot-nox): no figures");
  try {
    const TaskConfig circle = load_task(plan.circle_task_file);
    r.fig.samples_per_trial = circle.samples_per_trial;
    r.fig.period_s = circle.sample_period_s;
    r.fk = make_forward_kinematics(circle.arm);
  } catch (const std::exception& e) {
    warnings.push_back(std::string("no end-effector paths: ") + e.what());
  }
  std::ostringstream md;
  write_intro(md, r);
  write_stages(md, plan, outcomes, out_dir);
  write_tables(md, r);
  write_figures(md, r);
  write_unstructured(md, r);
  write_forces(md, r);
  write_unseen(md, r);
  write_sensitivity(md, r);
  write_compliance(md, r, warnings);
  write_warnings(md, outcomes, warnings);
  std::ofstream((fs::path(out_dir) / "RESULTS.md").string()) << md.str();
  return warnings;
}

}  // namespace purkinje::app
