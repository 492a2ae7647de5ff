// The control channel over a real Unix socket in a temp folder, a loop running meanwhile.
#include <gtest/gtest.h>

#include <sys/inotify.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

namespace fs = std::filesystem;

constexpr double kPeriodS = 0.002;
const std::string kPluginDir = PURKINJE_TEST_PLUGIN_DIR;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

ControllerConfig two_joint_config() {
  ControllerConfig config;
  config.dof = 2;
  config.period_s = kPeriodS;
  config.joint_names = {"a", "b"};
  config.effort_limit_nm = {10.0, 10.0};
  return config;
}

LoadedController load_configured(const std::string& name_or_path) {
  LoadedController c = LoadedController::load(name_or_path, {kPluginDir});
  c.configure(two_joint_config());
  return c;
}

class ControlChannelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir_template[] = "/tmp/purkinje_ctl_XXXXXX";
    ASSERT_NE(::mkdtemp(dir_template), nullptr);
    dir_ = dir_template;
    socket_ = (fs::path(dir_) / kControlSocketName).string();
    manager_.add(load_configured("hold"));
    manager_.add(load_configured("position"));
    manager_.set_fallback("hold");
    ASSERT_TRUE(loop_.set_controller(manager_.find("hold")));
  }
  void TearDown() override {
    stop_loop();
    fs::remove_all(dir_);
  }
  // A lockstep loop on its own thread until a `stop`.
  void start_loop() {
    loop_thread_ = std::thread([this] { loop_ok_ = loop_.run_ticks(~0ull).is_ok(); });
  }
  void stop_loop() {
    if (!loop_thread_.joinable()) return;
    loop_.request_stop();
    loop_thread_.join();
  }

  hal::MockHardware hw_{2, {"a", "b"}, JointVector{10.0, 10.0}, true,
                        {CommandMode::kPosition, CommandMode::kTorque}, kPeriodS};
  ControlLoop loop_{hw_, {1.0 / kPeriodS, ClockMode::kLockstep}};
  ControllerManager manager_{loop_};
  std::string dir_;
  std::string socket_;
  std::thread loop_thread_;
  bool loop_ok_ = false;
};

TEST_F(ControlChannelTest, StatusSwitchAndStopOverTheSocket) {
  ControlChannel channel(manager_, socket_);
  start_loop();
  const std::string before = control_request(socket_, "status");
  EXPECT_TRUE(contains(before, "\"ok\":true,\"active\":\"hold\",\"fallback\":\"hold\"")) << before;
  EXPECT_TRUE(contains(before, "\"loaded\":[\"hold\",\"position\"]")) << before;
  EXPECT_TRUE(contains(before, "\"tick_us\":{\"p50\":")) << before;
  EXPECT_TRUE(contains(before, "\"stale_ticks\":0,\"state_stale\":false")) << before;  // the mock is never stale

  EXPECT_EQ(control_request(socket_, "switch position"), "{\"ok\":true,\"active\":\"position\"}");
  EXPECT_EQ(loop_.active_controller(), manager_.find("position"));
  const std::string after = control_request(socket_, "status");
  EXPECT_TRUE(contains(after, "\"active\":\"position\"")) << after;
  EXPECT_TRUE(contains(after, "\"kind\":\"switched\",\"from\":\"hold\",\"to\":\"position\"")) << after;
  EXPECT_TRUE(contains(after, "\"events_total\":1,")) << after;

  EXPECT_EQ(control_request(socket_, "stop"), "{\"ok\":true,\"stopping\":true}");
  loop_thread_.join();  // the stop ended the run
  EXPECT_TRUE(loop_ok_);
  EXPECT_TRUE(manager_.stop_requested());
}

TEST_F(ControlChannelTest, TheSocketIsReadableByItsOwnerOnlyAndRemovedAfter) {
  {
    ControlChannel channel(manager_, socket_);
    struct stat st {};
    ASSERT_EQ(::stat(socket_.c_str(), &st), 0);
    EXPECT_TRUE(S_ISSOCK(st.st_mode));
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    EXPECT_EQ(st.st_uid, ::geteuid());
  }
  EXPECT_FALSE(fs::exists(socket_));
}

// Bound, then chmod'ed, a socket is open to others in between (under the usual umask 0022
// anyone may connect to a 0755 socket). Staged in a 0700 folder instead, it arrives under its
// name by a rename, already 0600: never created there, never changed there. Under umask 0 the
// difference would be widest; the events tell it whatever the umask.
TEST_F(ControlChannelTest, TheSocketArrivesUnderItsNameAlreadyPrivate) {
  const int watch = ::inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  ASSERT_GE(watch, 0);
  ASSERT_GE(::inotify_add_watch(watch, dir_.c_str(), IN_CREATE | IN_MOVED_TO | IN_ATTRIB), 0);
  const mode_t umask_before = ::umask(0);
  { ControlChannel channel(manager_, socket_); }
  ::umask(umask_before);
  std::vector<std::string> events;  // on control.sock, in order
  alignas(inotify_event) char buffer[4096];
  for (ssize_t n; (n = ::read(watch, buffer, sizeof(buffer))) > 0;)
    for (ssize_t at = 0; at < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
      if (e->len > 0 && std::string(e->name) == kControlSocketName)
        events.push_back((e->mask & IN_CREATE) != 0 ? "create" : (e->mask & IN_MOVED_TO) != 0 ? "moved_to" : "attrib");
      at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
    }
  ::close(watch);
  EXPECT_EQ(events, std::vector<std::string>{"moved_to"});
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 0);  // the staging folder is gone
}

// A server killed between making its staging folder and removing it left `.ctlXXXXXX` behind
// (empty, or holding its socket): the next server of the folder clears it.
TEST_F(ControlChannelTest, AStagingFolderADeadServerLeftIsClearedByTheNext) {
  fs::create_directory(dir_ + "/.ctlAbC123");
  fs::create_directory(dir_ + "/.ctlZz9876");
  std::ofstream(dir_ + "/.ctlZz9876/s") << "";
  fs::create_directory(dir_ + "/.ctl-not-ours");  // another name: left alone
  { ControlChannel channel(manager_, socket_); }
  EXPECT_FALSE(fs::exists(dir_ + "/.ctlAbC123"));
  EXPECT_FALSE(fs::exists(dir_ + "/.ctlZz9876"));
  EXPECT_TRUE(fs::exists(dir_ + "/.ctl-not-ours"));
}

TEST_F(ControlChannelTest, ErrorsAreOneJsonLineNamingTheProblem) {
  ControlChannel channel(manager_, socket_);
  const std::string unknown = control_request(socket_, "switch cerebellum");
  EXPECT_TRUE(contains(unknown, "\"ok\":false")) << unknown;
  EXPECT_TRUE(contains(unknown, "switch cerebellum: no such controller (loaded: hold, position)")) << unknown;
  const std::string verb = control_request(socket_, "jump");
  EXPECT_TRUE(contains(verb, "unknown request 'jump': expected status, stop, estop, switch NAME or load PATH")) << verb;
  const std::string load = control_request(socket_, "load /nowhere/libpurkinje_x.so");
  EXPECT_TRUE(contains(load, "takes no plugins while it runs")) << load;
  EXPECT_EQ(unknown.find('\n'), std::string::npos);
}

TEST_F(ControlChannelTest, LoadGoesThroughTheAppsLoaderThenSwitches) {
  ControlLoop loop(hw_, {1.0 / kPeriodS, ClockMode::kLockstep});
  ControllerManager manager(loop);
  manager.add(load_configured("hold"));
  manager.set_loader([](const std::string& path) { return load_configured(path); });
  ASSERT_TRUE(loop.set_controller(manager.find("hold")));
  ControlChannel channel(manager, socket_);
  std::thread runner([&] { loop.run_ticks(~0ull); });

  const std::string path = kPluginDir + "/libpurkinje_position.so";
  EXPECT_EQ(control_request(socket_, "load " + path), "{\"ok\":true,\"loaded\":\"position\"}");
  const std::string again = control_request(socket_, "load " + path);
  EXPECT_TRUE(contains(again, "'position' is already loaded")) << again;
  const std::string missing = control_request(socket_, "load " + dir_ + "/libpurkinje_none.so");
  EXPECT_TRUE(contains(missing, "\"ok\":false")) << missing;
  EXPECT_TRUE(contains(missing, dir_ + "/libpurkinje_none.so")) << missing;
  EXPECT_EQ(control_request(socket_, "switch position"), "{\"ok\":true,\"active\":\"position\"}");
  loop.request_stop();
  runner.join();
}

TEST_F(ControlChannelTest, ASwitchWhileNoLoopRunsStaysPendingUntilTheNextTick) {
  ControlChannel channel(manager_, socket_);
  EXPECT_EQ(control_request(socket_, "switch position"), "{\"ok\":true,\"pending\":\"position\"}");
  ASSERT_TRUE(loop_.run_ticks(1));
  EXPECT_EQ(manager_.active_name(), "position");
}

TEST_F(ControlChannelTest, RefusesALiveSocketOrAnotherFileAndReplacesAStaleOne) {
  {
    ControlChannel first(manager_, socket_);
    EXPECT_THROW(ControlChannel second(manager_, socket_), purkinje::ResourceError);
  }
  // A socket left by a run that died: bound, never served.
  const int stale = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strcpy(address.sun_path, socket_.c_str());
  ASSERT_EQ(::bind(stale, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  ::close(stale);
  { ControlChannel replaced(manager_, socket_); }

  std::ofstream(socket_) << "not a socket\n";
  try {
    ControlChannel channel(manager_, socket_);
    FAIL() << "a regular file was replaced";
  } catch (const purkinje::ResourceError& e) {
    EXPECT_TRUE(contains(e.what(), socket_ + ": exists and is not a socket")) << e.what();
  }
}

TEST(ControlRequest, NamesTheSocketItCannotReach) {
  try {
    control_request("/tmp/purkinje_no_such_dir/control.sock", "status");
    FAIL() << "no error";
  } catch (const purkinje::ResourceError& e) {
    EXPECT_TRUE(contains(e.what(), "/tmp/purkinje_no_such_dir/control.sock: cannot connect")) << e.what();
  }
  const std::string too_long = "/tmp/" + std::string(120, 'x') + "/control.sock";
  try {
    control_request(too_long, "status");
    FAIL() << "no error";
  } catch (const purkinje::ConfigError& e) {  // the folder given is the user's to shorten
    EXPECT_TRUE(contains(e.what(), "control socket path: expected 1..107 characters")) << e.what();
  }
}

// In a child that becomes `nobody`: 0 when refused with the channel's reply, 2 when it
// could not connect at all, 1 otherwise. Only system calls after fork (other threads run).
int connect_as_nobody(const std::string& socket_path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strcpy(address.sun_path, socket_path.c_str());
  const pid_t pid = ::fork();
  if (pid == 0) {
    constexpr uid_t kNobody = 65534;
    if (::setgid(kNobody) != 0 || ::setuid(kNobody) != 0) ::_exit(3);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) ::_exit(2);
    const char request[] = "status\n";
    // The server may refuse and close before this: no SIGPIPE, and its reply is still there to read.
    (void)::send(fd, request, sizeof(request) - 1, MSG_NOSIGNAL);
    char reply[256] = {};
    std::size_t got = 0;
    for (ssize_t n; got < sizeof(reply) - 1 && (n = ::read(fd, reply + got, sizeof(reply) - 1 - got)) > 0;)
      got += static_cast<std::size_t>(n);
    ::_exit(std::strstr(reply, "\"ok\":false,\"error\":\"permission denied") != nullptr ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -100 - WTERMSIG(status);
}

TEST_F(ControlChannelTest, RefusesAPeerOfAnotherUid) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to act as another uid";
  ControlChannel channel(manager_, socket_);
  // Root may connect anywhere, so the file mode is what stops `nobody` first...
  ::chmod(dir_.c_str(), 0755);
  EXPECT_EQ(connect_as_nobody(socket_), 2);
  // ...and with the mode opened up, the peer credential check still refuses it.
  ASSERT_EQ(::chmod(socket_.c_str(), 0666), 0);
  EXPECT_EQ(connect_as_nobody(socket_), 0);
  EXPECT_EQ(channel.refused_peers(), 1u);
  EXPECT_TRUE(contains(control_request(socket_, "status"), "\"ok\":true"));  // the owner still gets in
}

}  // namespace
}  // namespace purkinje
