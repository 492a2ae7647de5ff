#include "experiment/runner.hpp"

#include "experiment/stage_progress.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) { g_stop = 1; }

std::string join(const std::vector<std::uint64_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

// The CPUs this process may use, in order.
std::vector<int> usable_cpu_ids() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> ids;
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
      if (CPU_ISSET(cpu, &set)) ids.push_back(cpu);
  return ids;
}

// `cpu` >= 0: the stage runs on that CPU alone, so stages side by side do not share cores
// (and a controller's `pipeline: auto` sees one CPU and stays on one thread).
pid_t spawn(const std::string& program, const std::vector<std::string>& args, const std::string& log, int cpu) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (cpu >= 0) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    sched_setaffinity(0, sizeof(one), &one);
  }
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(program.c_str(), argv.data());
  std::fprintf(stderr, "purkinje experiment: cannot start %s\n", program.c_str());
  _exit(127);
}

// A stage stages.csv lacks (the command died before writing it): its own exit_code file, written
// when it ended, tells whether it finished.
StageOutcome outcome_in_stage_folder(const std::string& name, const std::string& out_dir) {
  StageOutcome o{name, false, -1, "", "not run (no record in stages.csv)", 0.0};
  const std::optional<StageExitCode> ended = read_stage_exit_code((fs::path(out_dir) / name).string());
  if (ended && ended->code == "0") {
    o.ok = true;
    o.exit_code = 0;
    o.why.clear();
    o.wall_s = ended->wall_s;
  }
  return o;
}

void write_stage_exit_code(const std::string& stage_dir, const StageOutcome& o) {
  const fs::path part = fs::path(stage_dir) / "exit_code.part";
  std::ofstream(part.string()) << o.exit_code << ' ' << static_cast<long>(o.wall_s) << '\n';
  std::error_code ignored;
  fs::rename(part, fs::path(stage_dir) / "exit_code", ignored);
}

}  // namespace

namespace {

enum class StageState { kPending, kRunning, kDone };

// The stages of one run_stages call: which are pending, running (as which child, on which
// CPU slot) and done, and the progress bar over all of them.
class StageRunner {
 public:
  StageRunner(const Plan& plan, const std::string& program, const std::string& out_dir, int jobs,
              const std::vector<StageOutcome>& done_before)
      : plan_(plan), program_(program), n_(plan.stages.size()), jobs_(jobs), out_(n_), dirs_(n_),
        state_(n_, StageState::kPending), started_(n_), cpus_(usable_cpu_ids()) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const Stage& s = plan.stages[i];
      dirs_[i] = (fs::path(out_dir) / s.name).string();
      total += s.trials;
      if (i < done_before.size() && done_before[i].ok) {
        out_[i] = done_before[i];
        state_[i] = StageState::kDone;
        ++finished_;
        finished_trials_ += trials_done(dirs_[i]);
        continue;
      }
      write_stage_files(s, dirs_[i]);
      out_[i].name = s.name;
      out_[i].log = (fs::path(dirs_[i]) / "run.log").string();
    }
    progress_ = std::make_unique<StageProgress>(total, finished_trials_);
  }

  std::vector<StageOutcome> run() {
    while (finished_ < n_) {
      start_ready();
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0 && running_.count(pid) != 0) {
        reap(pid, status);
        continue;
      }
      if (pid < 0 && running_.empty() && finished_ < n_) continue;  // nothing running: start the next
      show_running();
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    progress_->show(finished_trials_, finished_, n_, "", true);
    return out_;
  }

 private:
  std::size_t index_of(const std::string& name) const {
    for (std::size_t i = 0; i < n_; ++i)
      if (plan_.stages[i].name == name) return i;
    return n_;
  }

  std::size_t free_slot() const {
    std::size_t slot = 0;
    while (std::any_of(slot_of_.begin(), slot_of_.end(), [&](const auto& held) { return held.second == slot; })) ++slot;
    return slot;
  }

  void finish_unrun(std::size_t i, const std::string& why) {
    state_[i] = StageState::kDone;
    ++finished_;
    out_[i].why = why;
  }

  // Starts pending stages, up to `jobs` at once, each after the stage it depends on succeeded.
  void start_ready() {
    for (std::size_t i = 0; i < n_ && running_.size() < static_cast<std::size_t>(jobs_); ++i) {
      if (state_[i] != StageState::kPending) continue;
      const Stage& s = plan_.stages[i];
      const std::size_t dep = s.depends_on.empty() ? n_ : index_of(s.depends_on);
      const bool dep_failed = dep < n_ && state_[dep] == StageState::kDone && !out_[dep].ok;
      if (g_stop != 0 || dep_failed) {
        finish_unrun(i, g_stop != 0 ? "not run: interrupted" : "not run: " + s.depends_on + " failed");
        progress_->note("stage " + s.name + ": " + out_[i].why);
        continue;
      }
      if (dep < n_ && state_[dep] != StageState::kDone) continue;
      start(i);
    }
  }

  void start(std::size_t i) {
    const Stage& s = plan_.stages[i];
    std::vector<std::string> args = {"run", (fs::path(dirs_[i]) / "task.yaml").string(), "--out", dirs_[i], "--replace", "--telemetry",
                                     telemetry_argument(s)};
    const std::size_t slot = free_slot();
    const int cpu = jobs_ > 1 && !cpus_.empty() ? cpus_[slot % cpus_.size()] : -1;
    std::error_code ignored;
    fs::remove(fs::path(dirs_[i]) / "exit_code", ignored);
    const pid_t pid = spawn(program_, args, out_[i].log, cpu);
    started_[i] = std::chrono::steady_clock::now();
    if (pid < 0) {
      finish_unrun(i, "cannot fork");
      return;
    }
    running_[pid] = i;
    slot_of_[pid] = slot;
    state_[i] = StageState::kRunning;
  }

  void reap(pid_t pid, int status) {
    const std::size_t i = running_[pid];
    running_.erase(pid);
    slot_of_.erase(pid);
    state_[i] = StageState::kDone;
    ++finished_;
    StageOutcome& o = out_[i];
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_[i]).count();
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.ok = o.exit_code == 0;
    if (!o.ok)
      o.why = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                  : "exit code " + std::to_string(o.exit_code);
    write_stage_exit_code(dirs_[i], o);
    finished_trials_ += trials_done(dirs_[i]);
    progress_->note("stage " + plan_.stages[i].name + (o.ok ? ": done" : ": FAILED (" + o.why + "), see " + o.log) +
                    " in " + std::to_string(static_cast<long>(o.wall_s)) + " s");
  }

  void show_running() {
    std::uint64_t done = finished_trials_;
    std::string names;
    for (const auto& [p, i] : running_) {
      done += trials_done(dirs_[i]);
      names += (names.empty() ? "" : ", ") + plan_.stages[i].name;
    }
    progress_->show(done, finished_, n_, names, false);
  }

  const Plan& plan_;
  const std::string& program_;
  const std::size_t n_;
  const int jobs_;
  std::vector<StageOutcome> out_;
  std::vector<std::string> dirs_;
  std::vector<StageState> state_;
  std::vector<std::chrono::steady_clock::time_point> started_;
  const std::vector<int> cpus_;  // jobs > 1: each running stage holds a slot, and a slot is a CPU
  std::map<pid_t, std::size_t> running_;
  std::map<pid_t, std::size_t> slot_of_;
  std::uint64_t finished_trials_ = 0;
  std::size_t finished_ = 0;
  std::unique_ptr<StageProgress> progress_;
};

}  // namespace

std::vector<StageOutcome> run_stages(const Plan& plan, const std::string& program, const std::string& out_dir, int jobs,
                                     const std::vector<StageOutcome>& done_before) {
  StageRunner runner(plan, program, out_dir, jobs, done_before);
  const StopOnSignal stop;
  return runner.run();
}

StopOnSignal::StopOnSignal() {
  g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
  sigaction(SIGHUP, &sa, &old_hup_);  // a login session that drops: stages.csv is still written
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGHUP, &old_hup_, nullptr);
}

bool StopOnSignal::requested() const { return g_stop != 0; }

void write_stage_files(const Stage& stage, const std::string& dir) {
  fs::create_directories(dir);
  std::ofstream((fs::path(dir) / "task.yaml").string()) << stage.task_yaml;
  for (const auto& [name, text] : stage.files) std::ofstream((fs::path(dir) / name).string()) << text;
}

std::string telemetry_argument(const Stage& stage) {
  return stage.telemetry_trials.empty() ? "none" : join(stage.telemetry_trials);
}

void save_outcomes(const std::vector<StageOutcome>& outcomes, double wall_s, const std::string& out_dir) {
  std::ofstream out((fs::path(out_dir) / "stages.csv").string());
  out << "stage,ok,exit_code,wall_s,why\n";
  for (const StageOutcome& o : outcomes) out << o.name << ',' << o.ok << ',' << o.exit_code << ',' << o.wall_s << ',' << o.why << '\n';
  out << "(experiment),1,0," << wall_s << ",\n";
}

namespace {
std::map<std::string, StageOutcome> read_outcomes(const std::string& out_dir) {
  std::map<std::string, StageOutcome> by_name;
  std::ifstream in((fs::path(out_dir) / "stages.csv").string());
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    StageOutcome o;
    std::string ok, code, wall;
    std::getline(row, o.name, ',');
    std::getline(row, ok, ',');
    std::getline(row, code, ',');
    std::getline(row, wall, ',');
    std::getline(row, o.why);
    o.ok = ok == "1";
    o.exit_code = std::atoi(code.c_str());
    o.wall_s = std::atof(wall.c_str());
    by_name[o.name] = o;
  }
  return by_name;
}
}  // namespace

std::optional<StageExitCode> read_stage_exit_code(const std::string& stage_dir) {
  std::ifstream in((fs::path(stage_dir) / "exit_code").string());
  if (!in) return std::nullopt;
  StageExitCode e;
  in >> e.code >> e.wall_s;
  return e;
}

std::vector<StageOutcome> finished_stages(const Plan& plan, const std::string& out_dir) {
  const std::map<std::string, StageOutcome> recorded = read_outcomes(out_dir);
  std::vector<StageOutcome> out;
  for (const Stage& s : plan.stages) {
    auto it = recorded.find(s.name);
    StageOutcome o = it != recorded.end() ? it->second : outcome_in_stage_folder(s.name, out_dir);
    o.log = (fs::path(out_dir) / s.name / "run.log").string();
    out.push_back(o);
  }
  return out;
}

double recorded_wall_s(const std::string& out_dir) {
  const std::map<std::string, StageOutcome> recorded = read_outcomes(out_dir);
  auto it = recorded.find("(experiment)");
  return it == recorded.end() ? 0.0 : it->second.wall_s;
}

}  // namespace purkinje::app
