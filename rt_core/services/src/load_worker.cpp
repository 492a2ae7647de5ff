#include "load_worker.hpp"

#include <exception>
#include <utility>

namespace purkinje {

using State = LoadWorker::Job::State;

LoadWorker::LoadWorker(ControllerManager& manager, std::function<void()> on_done)
    : manager_(manager), on_done_(std::move(on_done)), thread_([this] { work(); }) {}

LoadWorker::~LoadWorker() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    for (const auto& job : queue_) job->state = State::kExpired;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

std::shared_ptr<LoadWorker::Job> LoadWorker::submit(std::string path, control_socket::Clock::time_point reply_by) {
  auto job = std::make_shared<Job>();
  job->path = std::move(path);
  job->reply_by = reply_by;
  {
    const std::lock_guard lock(mutex_);
    queue_.push_back(job);
  }
  wake_.notify_one();
  return job;
}

LoadWorker::Outcome LoadWorker::outcome(Job& job, control_socket::Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (job.state == State::kDone) return Outcome::kDone;
  if (job.state == State::kExpired) return Outcome::kTimedOut;
  if (job.state == State::kCommitted || now < job.reply_by) return Outcome::kPending;
  job.state = State::kExpired;
  return Outcome::kTimedOut;
}

void LoadWorker::work() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      // Told it timed out, or about to be: not started at all.
      if (job->state == State::kExpired || control_socket::Clock::now() >= job->reply_by) {
        job->state = State::kExpired;
        continue;
      }
      job->state = State::kRunning;
    }
    run(*job);
  }
}

void LoadWorker::run(Job& job) {
  std::string loaded, error;
  try {
    loaded = manager_.load_if(job.path, [&] { return commit(job); });
    if (loaded.empty()) return;  // expired meanwhile: unloaded, never registered
  } catch (const std::exception& e) {
    error = e.what();
  }
  {
    const std::lock_guard lock(mutex_);
    if (job.state == State::kExpired) return;  // failed after its client heard it timed out
    job.state = State::kDone;
    job.loaded = std::move(loaded);
    job.error = std::move(error);
  }
  on_done_();
}

// The one moment that decides whether a loaded controller takes effect.
bool LoadWorker::commit(Job& job) {
  const std::lock_guard lock(mutex_);
  if (job.state == State::kExpired || stopping_) {
    job.state = State::kExpired;
    return false;
  }
  job.state = State::kCommitted;
  return true;
}

}  // namespace purkinje
