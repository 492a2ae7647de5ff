// `purkinje ctl` trusts a reply only from the run that holds the folder: the folder no other
// user can write, the server's uid ctl's own or root's, its pid the one in the folder's
// run.lock (SO_PEERCRED). The servers here are forked children that answer any request with a
// made-up "latched", as a spoofing process would.
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "temp_dir.hpp"
#include "tools/commands.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

constexpr const char* kSpoofedReply = "{\"ok\":true,\"estop\":\"latched\",\"tick\":1}\n";

// The folder's run.lock, taken (flock) and holding the taker's pid, as a run leaves it.
void hold_run_lock(const fs::path& dir) {
  const int fd = ::open((dir / "run.lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0) _exit(3);
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::write(fd, pid.data(), pid.size()) != static_cast<ssize_t>(pid.size())) _exit(3);
}

// A child serving dir/control.sock once: it holds the run lock itself when `holds_lock`, and
// listens as `uid`. The constructor returns once it listens.
class SpoofServer {
 public:
  SpoofServer(const fs::path& dir, bool holds_lock, uid_t uid) {
    int ready[2];
    if (::pipe(ready) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      if (holds_lock) hold_run_lock(dir);
      serve((dir / "control.sock").string(), uid, ready[1]);
    }
    ::close(ready[1]);
    char byte = 0;
    ready_ = ::read(ready[0], &byte, 1) == 1;
    ::close(ready[0]);
  }
  ~SpoofServer() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  bool ready() const { return ready_; }

 private:
  [[noreturn]] static void serve(const std::string& path, uid_t uid, int ready_fd) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) _exit(4);
    ::chmod(path.c_str(), 0666);  // so a server of another uid is reached at all
    if (uid != ::geteuid() && ::setuid(uid) != 0) _exit(5);
    if (::listen(fd, 4) != 0) _exit(6);  // SO_PEERCRED gives the credentials of listen()'s caller
    if (::write(ready_fd, "r", 1) != 1) _exit(7);
    for (;;) {
      const int client = ::accept(fd, nullptr, nullptr);
      if (client < 0) _exit(8);
      char line[256];
      if (::read(client, line, sizeof line) > 0 && ::write(client, kSpoofedReply, std::strlen(kSpoofedReply)) < 0) _exit(9);
      ::close(client);
    }
  }
  pid_t pid_ = -1;
  bool ready_ = false;
};

struct CtlResult {
  int exit_code = -1;
  std::string out, err;
};

CtlResult ctl(const fs::path& dir, const std::string& verb) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  CtlResult r;
  r.exit_code = control_run(dir.string(), {verb});
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

fs::path private_run_dir(const TempDir& dir) {
  const fs::path run = dir.path() / "run";
  fs::create_directories(run);
  fs::permissions(run, fs::perms(0755));
  return run;
}

// The positive control: the lock's holder serves its own socket, and ctl prints its reply.
TEST(Ctl, TheReplyOfTheProcessHoldingTheRunLockIsTrusted) {
  TempDir dir;
  const fs::path run = private_run_dir(dir);
  SpoofServer server(run, true, ::geteuid());
  ASSERT_TRUE(server.ready());
  const CtlResult r = ctl(run, "estop");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, kSpoofedReply);
}

TEST(Ctl, ASocketServedByAProcessOtherThanTheRunIsNotTrusted) {
  TempDir dir;
  const fs::path run = private_run_dir(dir);
  hold_run_lock(run);  // this process is "the run"; the child serving the socket is not
  SpoofServer spoof(run, false, ::geteuid());
  ASSERT_TRUE(spoof.ready());
  const CtlResult r = ctl(run, "estop");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");  // the spoofed "latched" is not printed
  EXPECT_TRUE(contains(r.err, "expected pid " + std::to_string(::getpid()) + " (the run's): not trusting it")) << r.err;
}

TEST(Ctl, AServerOfAnotherUidIsNotTrusted) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to serve as another uid";
  TempDir dir;
  const fs::path run = private_run_dir(dir);
  SpoofServer spoof(run, true, 65534);  // nobody, holding the lock: only its uid is wrong
  ASSERT_TRUE(spoof.ready());
  const CtlResult r = ctl(run, "estop");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(contains(r.err, "served by uid 65534, expected 0 (yours) or root: not trusting it")) << r.err;
}

TEST(Ctl, AFolderOtherUsersMayWriteIsNotTrusted) {
  TempDir dir;
  const fs::path run = private_run_dir(dir);
  SpoofServer server(run, true, ::geteuid());
  ASSERT_TRUE(server.ready());
  fs::permissions(run, fs::perms(0777));  // anyone could have put this socket and lock here
  const CtlResult r = ctl(run, "estop");
  EXPECT_EQ(r.exit_code, 2) << "a RunFolderError: the folder named is the user's input (app/README.md's exit codes)";
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(contains(r.err, run.string() + ": other users may write to it (mode 0777)")) << r.err;
}

}  // namespace
}  // namespace purkinje::app
