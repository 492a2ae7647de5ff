// The control channel's second thread: `load` requests one at a time, so that dlopen and a
// slow configure never hold the thread that serves e-stops. A job carries its reply deadline:
// not started by then, it is dropped; finished after its client was told it timed out, its
// controller is unloaded, never registered.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "control_socket.hpp"
#include "purkinje/services/controller_manager.hpp"

namespace purkinje {

class LoadWorker {
 public:
  struct Job {
    std::string path;
    control_socket::Clock::time_point reply_by;
    // The rest under the worker's mutex.
    enum class State { kQueued, kRunning, kCommitted, kExpired, kDone } state = State::kQueued;
    std::string loaded;  // the registered name when done, or
    std::string error;   // why it failed
  };
  enum class Outcome { kPending, kDone, kTimedOut };

  // `on_done` is called on the worker's thread when a job has its result.
  LoadWorker(ControllerManager& manager, std::function<void()> on_done);
  // Drops the queued jobs and waits for the one under way (which is then not registered).
  ~LoadWorker();
  LoadWorker(const LoadWorker&) = delete;
  LoadWorker& operator=(const LoadWorker&) = delete;

  std::shared_ptr<Job> submit(std::string path, control_socket::Clock::time_point reply_by);
  // kTimedOut once `now` reaches the deadline of a job not yet committed: from then on it
  // never takes effect. A committed job is kPending until done (registering is quick).
  Outcome outcome(Job& job, control_socket::Clock::time_point now);

 private:
  void work();
  void run(Job& job);
  bool commit(Job& job);

  ControllerManager& manager_;
  std::function<void()> on_done_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Job>> queue_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace purkinje
