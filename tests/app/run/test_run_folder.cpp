// The --out folder a run owns: one run at a time (an exclusive lock, held for the run's life),
// an earlier run's outputs kept unless the run is told to replace them, a folder no other user
// can write (they could swap its control socket), a dead run's socket cleared. In this process,
// on the mock HAL with the hold controller (run_on_mock.hpp); the second run is a second TaskRun.
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "config/exit_code.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"
#include "run_on_mock.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;

using testing::EveryTwoTrials;
using testing::hold_on_circle;
using testing::OpenedRun;
using testing::run_steps;
using testing::TempDir;
using testing::text_of;

// Every file under `dir` with its bytes: what "no byte changed" compares.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = text_of(entry.path());
  return files;
}

std::size_t lines_in(const fs::path& file) {
  const std::string text = text_of(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The message of what `step` throws, with its exit code; "" when it throws nothing.
template <class Step>
std::string refusal(Step step, int& exit_code) {
  try {
    step();
  } catch (const std::exception& e) {
    exit_code = exit_code_for(e);
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A run of `trials` into `out`, checkpointed every 2 trials and stopped (as `ctl stop`) after `stop_after`.
void run_with_checkpoints(const fs::path& out, std::uint64_t trials, std::uint64_t stop_after) {
  EveryTwoTrials hooks(stop_after);
  RunOptions o = hold_on_circle(trials, out);
  o.hooks = &hooks;
  ASSERT_EQ(run_steps(o), kExitOk);
}

TEST(RunFolder, ASecondRunOnALiveFolderIsRefusedAndChangesNoByte) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  OpenedRun first(hold_on_circle(2, out));
  const auto before = snapshot(out);
  ASSERT_EQ(before.count("trials.csv"), 1u);

  int code = -1;
  const std::string why = refusal([&] { OpenedRun second(hold_on_circle(2, out)); }, code);
  ASSERT_NE(why, "") << "a second run opened the live run's folder";
  EXPECT_EQ(code, kExitUsage);
  EXPECT_TRUE(contains(why, out.string())) << why;
  EXPECT_TRUE(contains(why, "pid " + std::to_string(::getpid()))) << why;  // the holder: this process
  EXPECT_EQ(snapshot(out), before);

  EXPECT_EQ(first.finish(), kExitOk);  // the live run goes on undisturbed
  EXPECT_EQ(lines_in(out / "trials.csv"), 3u);  // the header, 2 trials
}

TEST(RunFolder, ASecondResumeOfALiveResumedRunIsRefusedAndChangesNoByte) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  run_with_checkpoints(out, 5, 3);  // checkpointed after trial 2, stopped after 3

  EveryTwoTrials no_stop(99);
  RunOptions resume;
  resume.resume_dir = out.string();
  resume.hooks = &no_stop;
  OpenedRun live(resume);
  const auto before = snapshot(out);

  int code = -1;
  const std::string why = refusal([&] { OpenedRun second(resume); }, code);
  ASSERT_NE(why, "") << "a second --resume opened the live run's folder";
  EXPECT_EQ(code, kExitUsage);
  EXPECT_TRUE(contains(why, "pid " + std::to_string(::getpid()))) << why;
  EXPECT_EQ(snapshot(out), before);

  EXPECT_EQ(live.finish(), kExitOk);
  EXPECT_EQ(lines_in(out / "trials.csv"), 6u);  // the header, 5 trials
}

TEST(RunFolder, AFolderWithAnEarlierRunsOutputsIsRefused) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run_steps(hold_on_circle(1, out)), kExitOk);
  const auto before = snapshot(out);
  int code = -1;
  const std::string why = refusal([&] { run_steps(hold_on_circle(2, out)); }, code);
  ASSERT_NE(why, "") << "a run wrote over an earlier run's outputs";
  EXPECT_EQ(code, kExitUsage);
  EXPECT_TRUE(contains(why, out.string() + ": holds the outputs of an earlier run")) << why;
  EXPECT_TRUE(contains(why, "--replace")) << why;
  EXPECT_EQ(snapshot(out), before);
}

// --replace: the earlier run's outputs go (a controller_state.bin it saved would otherwise sit
// beside a summary.json that says none was); what the run never writes stays.
TEST(RunFolder, WithReplaceAnEarlierRunsOutputsAreDeletedFirst) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  run_with_checkpoints(out, 2, 99);
  ASSERT_TRUE(fs::exists(out / "checkpoint"));
  dir.write("run/controller_state.bin", "an earlier controller's state");
  dir.write("run/notes.txt", "the user's");
  RunOptions again = hold_on_circle(1, out);
  again.replace = true;
  ASSERT_EQ(run_steps(again), kExitOk);
  EXPECT_FALSE(fs::exists(out / "controller_state.bin"));  // hold saves none
  // The checkpoint is this run's (its last trial is checkpointed), not the earlier one's.
  EXPECT_TRUE(contains(text_of(out / "checkpoint" / "progress.txt"), "trials_done 1\n"));
  EXPECT_EQ(lines_in(out / "trials.csv"), 2u);
  EXPECT_EQ(text_of(out / "notes.txt"), "the user's");
}

// Another user who may write the folder (or rename it in the folder above) can put a socket of
// their own where `ctl` looks for the run's: refused, sticky bit or not.
TEST(RunFolder, AFolderOtherUsersMayWriteIsRefused) {
  for (const fs::perms mode : {fs::perms(0777), fs::perms(01777), fs::perms(0775), fs::perms(0757)}) {
    TempDir dir;
    const fs::path out = dir.path() / "run";
    fs::create_directories(out);
    fs::permissions(out, mode);
    int code = -1;
    const std::string why = refusal([&] { run_steps(hold_on_circle(1, out)); }, code);
    EXPECT_TRUE(contains(why, out.string() + ": other users may write to it")) << std::oct << int(mode) << ": " << why;
    EXPECT_EQ(code, kExitUsage);
    EXPECT_FALSE(fs::exists(out / "run.lock"));  // nothing made in it
  }
  TempDir dir;
  const fs::path open = dir.path() / "open";
  fs::create_directories(open);
  fs::permissions(open, fs::perms(0777));
  int code = -1;
  const std::string why = refusal([&] { run_steps(hold_on_circle(1, open / "run")); }, code);
  EXPECT_TRUE(contains(why, (open / "run").string() + ": other users may rename it: " + open.string())) << why;
  EXPECT_EQ(code, kExitUsage);
  // A sticky folder above (as /tmp, where TempDir lives) lets no one rename what is not theirs.
  fs::permissions(open, fs::perms(01777));
  EXPECT_EQ(run_steps(hold_on_circle(1, open / "run")), kExitOk);
}

// A run killed with SIGKILL leaves its socket file; the next run on the folder (here a resume
// of it, which holds the lock, so no live run can own the socket) replaces it and serves.
TEST(RunFolder, AStaleSocketOfADeadRunIsClearedByTheNextRun) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  run_with_checkpoints(out, 4, 3);
  {  // what a dead run leaves: a socket file nobody listens on
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    const std::string path = (out / kControlSocketName).string();
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
    ::close(fd);
  }
  ASSERT_TRUE(fs::is_socket(out / kControlSocketName));
  RunOptions resume;
  resume.resume_dir = out.string();
  ASSERT_EQ(run_steps(resume), kExitOk);
  EXPECT_FALSE(fs::exists(out / kControlSocketName));
  EXPECT_EQ(lines_in(out / "trials.csv"), 5u);
}

}  // namespace
}  // namespace purkinje::app
