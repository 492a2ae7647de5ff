#include "run/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"
#include "run/checkpoint.hpp"
#include "run/checkpoint_resume.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

// What `purkinje run` writes into its folder (app/README.md), as an earlier run leaves it.
const std::vector<std::string> kRunOutputs = {
    kRunRecordName,   "trials.csv",       "summary.json",    "telemetry.csv",        kResumedTelemetryName,
    "controller_state.bin", kCheckpointFolder, "mae.png",    "joints_first.png",     "joints_last.png",
    "ee_path.png",    "plots.gp",         "plots.log",       "plot_first_trial.dat", "plot_last_trial.dat"};

std::string errno_text() { return std::strerror(errno); }

std::string mode_text(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

struct stat stat_of(const std::string& path, const std::string& dir) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ResourceError(dir + ": cannot read " + path + ": " + errno_text());
  return st;
}

// mkdir of each missing folder of `dir`, 0755 (less the umask): a umask of 002 would otherwise
// make a folder this run then refuses.
void make_folders(const std::string& dir) {
  fs::path at;
  for (const fs::path& part : fs::path(dir)) {
    at /= part;
    if (::mkdir(at.c_str(), 0755) != 0 && errno != EEXIST)
      throw ResourceError(dir + ": cannot create the output folder: " + errno_text() + " (at " + at.string() + ")");
  }
}

std::string read_lock_pid(const std::string& lock_path) {
  std::ifstream in(lock_path);
  std::string pid;
  in >> pid;
  return pid.empty() ? "unknown" : pid;
}

// The folder's lock, taken without waiting, with this process's pid written into it.
int take_lock(const std::string& dir) {
  const std::string path = (fs::path(dir) / kRunLockName).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw ResourceError(path + ": cannot open the run's lock: " + errno_text());
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK)
      throw RunFolderError(dir + ": in use by another run (pid " + read_lock_pid(path) + " holds " + path +
                           "): wait for it to end, or choose another --out folder");
    throw ResourceError(path + ": cannot lock the folder: " + std::strerror(error));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const std::string why = errno_text();
    ::close(fd);
    throw ResourceError(path + ": cannot write the run's pid: " + why);
  }
  return fd;
}

std::vector<std::string> earlier_outputs(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const std::string& name : kRunOutputs)
    if (fs::exists(fs::symlink_status(fs::path(dir) / name, ec))) found.push_back(name);
  return found;
}

void refuse_earlier_outputs(const std::string& dir) {
  const std::vector<std::string> found = earlier_outputs(dir);
  if (found.empty()) return;
  std::string names;
  for (const std::string& name : found) names += (names.empty() ? "" : ", ") + name;
  throw RunFolderError(dir + ": holds the outputs of an earlier run (" + names +
                       "): expected a new or empty folder; --replace deletes them, --resume " + dir +
                       " continues that run");
}

void remove_earlier_outputs(const std::string& dir) {
  for (const std::string& name : earlier_outputs(dir)) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw ResourceError((fs::path(dir) / name).string() + ": cannot remove (--replace): " + ec.message());
  }
}

// With the lock held no live run serves the folder: a socket there is a dead run's.
void remove_dead_socket(const std::string& dir) {
  const std::string path = (fs::path(dir) / kControlSocketName).string();
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) ::unlink(path.c_str());
}

}  // namespace

void check_private_folder(const std::string& dir) {
  std::error_code ec;
  const fs::path real = fs::canonical(dir, ec);
  if (ec) throw ResourceError(dir + ": cannot read the folder: " + ec.message());
  const struct stat st = stat_of(real.string(), dir);
  if (!S_ISDIR(st.st_mode)) throw RunFolderError(dir + ": expected a folder");
  const uid_t me = ::geteuid();
  if (st.st_uid != me)
    throw RunFolderError(dir + ": owned by uid " + std::to_string(st.st_uid) + ", not by this user (uid " +
                         std::to_string(me) + "): its owner could replace the run's control socket; expected a "
                         "folder of your own");
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) != 0)
    throw RunFolderError(dir + ": other users may write to it (mode " + mode_text(st.st_mode) +
                         "): they could put a control socket of their own where `purkinje ctl` looks for the "
                         "run's; expected a folder only you can write (chmod go-w " + dir + ")");
  for (fs::path up = real.parent_path();; up = up.parent_path()) {
    const struct stat above = stat_of(up.string(), dir);
    const bool others_write = (above.st_mode & (S_IWGRP | S_IWOTH)) != 0 && (above.st_mode & S_ISVTX) == 0;
    if ((above.st_uid != me && above.st_uid != 0) || others_write)
      throw RunFolderError(dir + ": other users may rename it: " + up.string() + " (uid " +
                           std::to_string(above.st_uid) + ", mode " + mode_text(above.st_mode) +
                           ") lets them; expected the folders above it yours or root's, writable by others "
                           "only when sticky (as /tmp)");
    if (up == up.root_path()) break;
  }
}

RunFolder::RunFolder(const std::string& dir, FolderUse use) : dir_(dir) {
  make_folders(dir_);
  check_private_folder(dir_);
  lock_fd_ = take_lock(dir_);
  try {
    if (use == FolderUse::kFresh) refuse_earlier_outputs(dir_);
    if (use == FolderUse::kReplace) remove_earlier_outputs(dir_);
    remove_dead_socket(dir_);
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

RunFolder::~RunFolder() { ::close(lock_fd_); }

long run_folder_pid(const std::string& dir) {
  check_private_folder(dir);
  const std::string path = (fs::path(dir) / kRunLockName).string();
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0)
    throw RunFolderError(path + ": missing: no run has held " + dir + " (expected the lock `purkinje run` keeps there)");
  if (!S_ISREG(st.st_mode)) throw RunFolderError(path + ": expected a regular file (the run's lock)");
  if (st.st_uid != ::geteuid() && st.st_uid != 0)
    throw RunFolderError(path + ": owned by uid " + std::to_string(st.st_uid) + ", expected yours or root's");
  const std::string pid = read_lock_pid(path);
  if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9 || pid == "0")
    throw RunFolderError(path + ": expected the pid of the run that holds " + dir + ", got '" + pid + "'");
  return std::stol(pid);
}

}  // namespace purkinje::app
