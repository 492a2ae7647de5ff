// The control channel under clients that do not play along: one that trickles its request,
// a `load` whose configure is slow, a request whose reply deadline passed. An e-stop latches
// within its tick bound whatever they do, and a request reported as timed out never runs.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "switch_test_controllers.hpp"
#include "temp_dir.hpp"
#include "two_joint_mock.hpp"

namespace purkinje {
namespace {

using namespace std::chrono_literals;
using test::at;
using test::kPeriodS;
using test::kRateHz;

const std::string kPluginDir = PURKINJE_TEST_PLUGIN_DIR;

// The loop latches at the tick after the request reaches it; what lies between the client's
// send and that tick is the channel thread's wake-up, which this shared 2-core machine delays
// by up to tens of ms (cyclictest max 33 ms here). 100 ticks (0.2 s) is that with slack, and
// still far below what a blocked channel costs (the trickler below holds it for 2 s, 1000 ticks).
constexpr std::uint64_t kEstopBoundTicks = 100;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class TickCounter final : public TickObserver {
 public:
  void on_tick(const TickRecord&) noexcept override { ticks.fetch_add(1, std::memory_order_release); }
  std::atomic<std::uint64_t> ticks{0};
};

// A client that connects and sends `request` one byte every `interval`; closes at scope exit.
class Trickler {
 public:
  Trickler(const std::string& socket_path, std::string request, std::chrono::milliseconds interval)
      : fd_(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strcpy(address.sun_path, socket_path.c_str());
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
    thread_ = std::thread([this, request = std::move(request), interval] {
      for (const char c : request) {
        if (::send(fd_, &c, 1, MSG_NOSIGNAL) != 1) return;
        std::unique_lock lock(mutex_);
        if (wake_.wait_for(lock, interval, [this] { return done_; })) return;
      }
    });
  }
  ~Trickler() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
    ::close(fd_);
  }
  bool connected() const { return connected_; }
  // What the server sent until it closed (or 5 s passed).
  std::string reply() {
    timeval tv{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    std::string text;
    char buffer[256];
    for (ssize_t n; (n = ::recv(fd_, buffer, sizeof(buffer), 0)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
    return text;
  }

 private:
  int fd_;
  bool connected_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

// A loader whose configure takes as long as the test wants: it blocks until released.
class SlowLoader {
 public:
  LoadedController operator()(const std::string& name) {
    calls.fetch_add(1);
    std::unique_lock lock(mutex_);
    started_ = true;
    wake_.notify_all();
    wake_.wait_for(lock, 10s, [this] { return released_; });
    LoadedController c = LoadedController::load(name, {kPluginDir});
    ControllerConfig config;
    config.dof = 2;
    config.period_s = kPeriodS;
    config.joint_names = {"a", "b"};
    config.effort_limit_nm = {test::kEffortLimitNm, test::kEffortLimitNm};
    c.configure(config);
    return c;
  }
  bool wait_started() {
    std::unique_lock lock(mutex_);
    return wake_.wait_for(lock, 5s, [this] { return started_; });
  }
  void release() {
    {
      const std::lock_guard lock(mutex_);
      released_ = true;
    }
    wake_.notify_all();
  }
  std::atomic<int> calls{0};

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool started_ = false;
  bool released_ = false;
};

class ChannelDeadlines : public ::testing::Test {
 protected:
  void SetUp() override {
    hw_.set_state(at(0.3, -0.6));
    loop_.set_observer(&counter_);
    ASSERT_TRUE(loop_.set_controller(&a_));
    manager_.add("a", a_);
    manager_.set_loader([this](const std::string& name) { return loader_(name); });
  }
  void TearDown() override {
    loader_.release();
    if (runner_.joinable()) {
      loop_.request_stop();
      runner_.join();
    }
  }
  // The loop on the wall clock, so that a tick is a period of time (2 ms).
  void start_loop() {
    runner_ = std::thread([this] { loop_.run_ticks(~0ull); });
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (counter_.ticks.load() < 5 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(1ms);
    ASSERT_GE(counter_.ticks.load(), 5u) << "the loop did not start ticking";
  }
  // Ticks from the request to the latch: 0 is the very next tick.
  std::uint64_t estop_latency_ticks() {
    const std::uint64_t asked_at = counter_.ticks.load(std::memory_order_acquire);
    std::string reply;
    try {
      reply = control_request(socket_, "estop");
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      return ~0ull;
    }
    EXPECT_TRUE(contains(reply, "\"estop\":\"latched\"")) << reply;
    EXPECT_TRUE(loop_.estopped());
    return loop_.estopped() ? loop_.estop_tick() - asked_at : ~0ull;
  }
  std::string socket_path() const { return (dir_.path() / kControlSocketName).string(); }

  app::testing::TempDir dir_;
  std::string socket_ = socket_path();
  hal::MockHardware hw_ = test::make_mock();
  test::ConstantTorque a_{"a", 1.0};
  TickCounter counter_;
  // Overrun faults off: a loaded machine must not hand the controller over mid-test.
  ControlLoop loop_{hw_, {kRateHz, ClockMode::kWallClock, 0}};
  ControllerManager manager_{loop_};
  SlowLoader loader_;
  std::thread runner_;
};

TEST_F(ChannelDeadlines, ATricklingClientDoesNotDelayAnEstop) {
  ControlChannel channel(manager_, socket_, &loop_);
  start_loop();
  // 20 bytes, one every 0.1 s: a request that takes 2 s to arrive, each read well inside any
  // per-read timeout.
  Trickler trickler(socket_, "status status status\n", 100ms);
  ASSERT_TRUE(trickler.connected());
  std::this_thread::sleep_for(200ms);  // the channel has accepted it and is reading it
  EXPECT_LE(estop_latency_ticks(), kEstopBoundTicks);
}

TEST_F(ChannelDeadlines, ASlowConfigureDoesNotDelayAnEstop) {
  ControlChannel channel(manager_, socket_, &loop_);
  start_loop();
  std::string load_reply;
  std::thread load([&] {
    try {
      load_reply = control_request(socket_, "load position");
    } catch (const std::exception& e) {
      load_reply = e.what();
    }
  });
  ASSERT_TRUE(loader_.wait_started());  // configure is under way, and stays so until released
  EXPECT_LE(estop_latency_ticks(), kEstopBoundTicks);
  const std::string status = control_request(socket_, "status");  // the channel still answers
  EXPECT_TRUE(contains(status, "\"ok\":true")) << status;
  loader_.release();
  load.join();
  EXPECT_EQ(load_reply, "{\"ok\":true,\"loaded\":\"position\"}");
}

TEST_F(ChannelDeadlines, ARequestThatDoesNotArriveByItsDeadlineIsDroppedNotApplied) {
  ControlChannel channel(manager_, socket_, &loop_);
  // "stop\n" a byte every 0.3 s: 1.5 s, past the 1 s the whole request has to arrive.
  Trickler trickler(socket_, "stop\n", 300ms);
  ASSERT_TRUE(trickler.connected());
  const std::string reply = trickler.reply();
  EXPECT_TRUE(contains(reply, "\"ok\":false")) << reply;
  EXPECT_TRUE(contains(reply, "request not complete within 1 s")) << reply;
  std::this_thread::sleep_for(600ms);  // the last byte has been sent by now
  EXPECT_FALSE(manager_.stop_requested());
}

std::string request_or_error(const std::string& socket, const std::string& line) {
  try {
    return control_request(socket, line);
  } catch (const std::exception& e) {
    return e.what();
  }
}

TEST_F(ChannelDeadlines, ALoadWhoseReplyTimedOutIsNeverApplied) {
  // A 0.3 s reply deadline keeps the test short; the default is 8 s.
  ControlChannel channel(manager_, socket_, &loop_, {1.0, 0.3});
  std::string running_reply, queued_reply;
  std::thread running([&] { running_reply = request_or_error(socket_, "load position"); });
  ASSERT_TRUE(loader_.wait_started());  // under way, and stays so past its deadline
  std::thread queued([&] { queued_reply = request_or_error(socket_, "load hold"); });
  running.join();
  queued.join();
  EXPECT_EQ(running_reply,
            "{\"ok\":false,\"timed_out\":true,\"error\":\"load position: timed out after 0.3 s, not applied\"}");
  EXPECT_EQ(queued_reply,
            "{\"ok\":false,\"timed_out\":true,\"error\":\"load hold: timed out after 0.3 s, not applied\"}");

  loader_.release();  // the first configure now ends, long after its client heard it failed
  // One load at a time, in order: once this one answers, both before it were dealt with.
  EXPECT_EQ(request_or_error(socket_, "load hold"), "{\"ok\":true,\"loaded\":\"hold\"}");
  EXPECT_EQ(manager_.find("position"), nullptr);  // finished too late: unloaded, never registered
  EXPECT_EQ(loader_.calls.load(), 2);             // the queued one was never started
  const std::string status = control_request(socket_, "status");
  EXPECT_TRUE(contains(status, "\"loaded\":[\"a\",\"hold\"]")) << status;
}

TEST_F(ChannelDeadlines, ConnectionsHeldOpenInNumbersDoNotKeepAnEstopOut) {
  ControlChannel channel(manager_, socket_, &loop_);
  start_loop();
  // More silent connections than the channel serves at once (32): the oldest make room.
  std::vector<std::unique_ptr<Trickler>> silent;
  for (int i = 0; i < 40; ++i) {
    silent.push_back(std::make_unique<Trickler>(socket_, "", 0ms));
    ASSERT_TRUE(silent.back()->connected());
  }
  EXPECT_LE(estop_latency_ticks(), kEstopBoundTicks);
  const std::string dropped = silent.front()->reply();
  EXPECT_TRUE(contains(dropped, "dropped: too many connections, and this one had not sent its request")) << dropped;
}

TEST_F(ChannelDeadlines, AnOverlongRequestIsRefusedWithItsLimit) {
  ControlChannel channel(manager_, socket_, &loop_);
  const std::string reply = request_or_error(socket_, "switch " + std::string(5000, 'x'));
  EXPECT_EQ(reply, "{\"ok\":false,\"error\":\"request longer than 4096 bytes: dropped\"}");
}

}  // namespace
}  // namespace purkinje
