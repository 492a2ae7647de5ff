// A program started in the background (the DDS tests' second process), always reaped:
// the destructor sends SIGTERM, then SIGKILL if it has not exited within a grace period.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace purkinje::app::testing {

class ChildProcess {
 public:
  // Runs `program args...` in `cwd` with stderr (and stdout) into `log_path`.
  ChildProcess(const std::string& program, const std::vector<std::string>& args, const std::string& cwd,
               const std::string& log_path) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      if (chdir(cwd.c_str()) != 0) _exit(127);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(program.c_str()));
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(program.c_str(), argv.data());
      _exit(127);
    }
  }
  ~ChildProcess() {
    if (pid_ <= 0 || exit_code_) return;
    kill(pid_, SIGTERM);
    if (!wait_exit(10.0)) {
      kill(pid_, SIGKILL);
      wait_exit(10.0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void signal(int sig) const {
    if (pid_ > 0 && !exit_code_) kill(pid_, sig);
  }
  // The exit code (128 + signal when killed); nullopt if still running after `bound_s`.
  std::optional<int> wait_exit(double bound_s) {
    if (exit_code_) return exit_code_;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound_s);
    for (;;) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace purkinje::app::testing
