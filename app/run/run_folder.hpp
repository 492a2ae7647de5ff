// A run's --out folder, held by one run at a time for the run's whole life: an exclusive lock
// (flock) on DIR/run.lock, taken before anything in the folder is touched and holding the
// run's pid, which `ctl` checks the control socket's server against. A folder another user
// may write is refused: they could put a socket of their own where `ctl` looks for the run's.
#pragma once

#include <string>

namespace purkinje::app {

inline constexpr const char* kRunLockName = "run.lock";

// What a run does with what an earlier run left in its folder.
enum class FolderUse {
  kFresh,    // refuses an earlier run's outputs
  kReplace,  // removes them first (`run --replace`)
  kResume,   // continues them (`run --resume`)
};

// Throws RunFolderError unless only this user (and root) can change what `dir` holds: `dir`
// owned by this user with no group or other write bit, sticky or not (a sticky folder still
// lets others create the socket's name while it is free); every folder above it owned by this
// user or root, and writable by others only when sticky (as /tmp: no one renames what is not
// theirs).
void check_private_folder(const std::string& dir);

class RunFolder {
 public:
  // Creates `dir` (its new folders mode 0755), checks it is private, takes its lock and writes
  // this process's pid into run.lock, then deals with an earlier run's outputs as `use` says.
  // A control socket found there is a dead run's (no live run holds the lock): removed.
  // Throws RunFolderError (held by a live run, naming its pid; an earlier run's outputs;
  // writable by others), ResourceError (the system refuses the folder or the lock).
  RunFolder(const std::string& dir, FolderUse use);
  ~RunFolder();  // releases the lock
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& path() const noexcept { return dir_; }

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

// The pid in `dir`'s run.lock, the run that holds (or last held) the folder. Throws
// RunFolderError when the folder is not private, the file is missing, owned by another user
// than this one or root, or holds no pid.
long run_folder_pid(const std::string& dir);

}  // namespace purkinje::app
