#include "purkinje/services/control_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "control_socket.hpp"
#include "load_worker.hpp"
#include "purkinje/json/json_string.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

using control_socket::Clock;
using control_socket::errno_text;
using control_socket::kMaxLineBytes;

constexpr double kLoopWaitS = 1.0;  // how long estop and switch wait for the loop's tick
// Connections served at once; past it the oldest still sending its request makes room.
constexpr std::size_t kMaxClients = 32;
constexpr int kBacklog = 16;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string json_number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

std::string error_reply(const std::string& what) { return "{\"ok\":false,\"error\":" + json_string(what) + "}"; }

std::string status_reply(const ControllerManager::Snapshot& s) {
  std::string out = "{\"ok\":true,\"active\":" + json_string(s.active) + ",\"fallback\":" + json_string(s.fallback) +
                    ",\"loaded\":[";
  for (std::size_t i = 0; i < s.loaded.size(); ++i) {
    if (i != 0) out += ',';
    out += json_string(s.loaded[i]);
  }
  out += "],\"switch_pending\":";
  out += s.switch_pending ? "true" : "false";
  out += ",\"ticks\":" + std::to_string(s.loop.ticks) + ",\"time_s\":" + json_number(s.loop.time_s) +
         ",\"overruns\":" + std::to_string(s.loop.overruns) +
         ",\"stale_ticks\":" + std::to_string(s.loop.stale_ticks) +
         ",\"state_stale\":" + (s.loop.state_stale ? "true" : "false") +
         ",\"telemetry_dropped\":" + std::to_string(s.loop.telemetry_dropped) + ",\"tick_us\":{\"p50\":" +
         json_number(s.loop.tick_p50_us) + ",\"p99\":" + json_number(s.loop.tick_p99_us) +
         ",\"max\":" + json_number(s.loop.tick_max_us) + "},\"events_total\":" + std::to_string(s.events_total) +
         ",\"events_dropped\":" + std::to_string(s.loop.events_dropped) + ",\"events\":[";
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const SwitchEvent& e = s.events[i];
    if (i != 0) out += ',';
    out += "{\"tick\":" + std::to_string(e.tick) + ",\"kind\":" +
           json_string(to_string(e.kind)) + ",\"from\":" + json_string(e.from) + ",\"to\":" + json_string(e.to) +
           ",\"detail\":" + json_string(e.detail) + "}";
  }
  return out + "]}";
}

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", s);
  return text;
}

bool peer_is_trusted(int fd) {
  ucred peer{};
  socklen_t size = sizeof(peer);
  return ::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &peer, &size) == 0 && (peer.uid == ::geteuid() || peer.uid == 0);
}

// A reply is one short line into an empty socket buffer: it never waits for the client.
void reply_and_close(int fd, const std::string& reply) {
  const std::string line = reply + "\n";
  (void)::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::close(fd);
}

}  // namespace

class ControlChannel::Server {
 public:
  Server(ControllerManager& manager, ControlLoop* estop_loop, ControlDeadlines deadlines, int listen_fd)
      : manager_(manager), estop_loop_(estop_loop), deadlines_(deadlines), listen_fd_(listen_fd),
        worker_(std::make_unique<LoadWorker>(manager, [this] { wake(); })) {
    if (::pipe2(wake_fd_, O_CLOEXEC | O_NONBLOCK) != 0) {
      const std::string why = errno_text();
      ::close(listen_fd_);
      throw ResourceError("control channel: cannot make its wake-up pipe: " + why);
    }
    thread_ = std::thread([this] { serve(); });
  }
  ~Server() {
    stopping_.store(true);
    wake();
    thread_.join();
    worker_.reset();  // before the pipe it wakes this thread through is closed
    for (const Client& c : clients_) ::close(c.fd);
    ::close(listen_fd_);
    ::close(wake_fd_[0]);
    ::close(wake_fd_[1]);
  }

  std::atomic<std::uint64_t> refused{0};

 private:
  // What a connection waits for: its request line, the loop's tick, or its load.
  enum class Wait { kRequest, kEstop, kSwitch, kLoad };
  struct Client {
    int fd = -1;
    Clock::time_point request_by, reply_by, loop_by;
    Wait wait = Wait::kRequest;
    std::string in;
    std::string argument;
    std::shared_ptr<LoadWorker::Job> job;
  };

  void wake() {
    const char byte = 0;
    (void)::write(wake_fd_[1], &byte, 1);  // a full pipe is a wake-up already pending
  }
  void serve();
  void accept_all(Clock::time_point now);
  void make_room();
  void read_from(Client& c, Clock::time_point now);
  // False when `c` is finished (replied and closed).
  bool dispatch(Client& c, Clock::time_point now);
  bool check_wait(Client& c, Clock::time_point now);
  std::string switch_outcome(const std::string& name);
  int poll_timeout_ms(Clock::time_point now) const;
  // Always false: `c` is done.
  bool finish(Client& c, const std::string& reply) {
    reply_and_close(c.fd, reply);
    c.fd = -1;
    return false;
  }

  ControllerManager& manager_;
  ControlLoop* estop_loop_;
  ControlDeadlines deadlines_;
  int listen_fd_;
  int wake_fd_[2] = {-1, -1};
  std::atomic<bool> stopping_{false};
  std::vector<Client> clients_;
  std::unique_ptr<LoadWorker> worker_;
  std::thread thread_;
};

void ControlChannel::Server::serve() {
  std::vector<pollfd> fds;
  for (;;) {
    fds.assign({{listen_fd_, POLLIN, 0}, {wake_fd_[0], POLLIN, 0}});
    // Only a client still sending is watched (a hung-up one waiting for its reply would wake it for nothing).
    for (const Client& c : clients_) fds.push_back({c.wait == Wait::kRequest ? c.fd : -1, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), poll_timeout_ms(Clock::now())) < 0 && errno != EINTR) return;
    if (stopping_.load()) return;
    char drain[64];
    while (::read(wake_fd_[0], drain, sizeof(drain)) > 0) {
    }
    const Clock::time_point now = Clock::now();
    // Requests already in first: an estop among them latches before anything else is done.
    for (std::size_t i = 0; i < clients_.size(); ++i)
      if (fds[i + 2].revents != 0) read_from(clients_[i], now);
    for (Client& c : clients_)
      if (c.fd >= 0) check_wait(c, now);
    std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
    if ((fds[0].revents & POLLIN) != 0) accept_all(now);
  }
}

void ControlChannel::Server::accept_all(Clock::time_point now) {
  for (int fd; (fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK)) >= 0;) {
    if (!peer_is_trusted(fd)) {
      refused.fetch_add(1);
      reply_and_close(fd, error_reply("permission denied: the control socket serves its owner only"));
      continue;
    }
    if (clients_.size() >= kMaxClients) make_room();
    if (clients_.size() >= kMaxClients) {
      reply_and_close(fd, error_reply("busy: " + std::to_string(kMaxClients) + " requests under way, try again"));
      continue;
    }
    Client c;
    c.fd = fd;
    c.request_by = now + seconds(deadlines_.request_s);
    c.reply_by = now + seconds(deadlines_.reply_s);
    clients_.push_back(std::move(c));
    read_from(clients_.back(), now);  // a client's line is usually there with its connection
    if (clients_.back().fd < 0) clients_.pop_back();
  }
}

// A client still sending when the table is full gives way: whoever holds connections open
// cannot keep the next one, an estop perhaps, out.
void ControlChannel::Server::make_room() {
  const auto oldest = std::find_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.wait == Wait::kRequest; });
  if (oldest == clients_.end()) return;
  reply_and_close(oldest->fd, error_reply("dropped: too many connections, and this one had not sent its request"));
  clients_.erase(oldest);
}

void ControlChannel::Server::read_from(Client& c, Clock::time_point now) {
  if (c.fd < 0 || c.wait != Wait::kRequest) return;
  char buffer[512];
  for (;;) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof(buffer), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) {  // the client closed: a last line without its newline still counts
      if (n == 0 && !c.in.empty() && dispatch(c, now)) return;
      if (c.fd >= 0) ::close(c.fd);
      c.fd = -1;
      return;
    }
    c.in.append(buffer, static_cast<std::size_t>(n));
    if (const auto end = c.in.find('\n'); end != std::string::npos) {
      c.in.resize(end);
      dispatch(c, now);
      return;
    }
    if (c.in.size() > kMaxLineBytes) {
      finish(c, error_reply("request longer than " + std::to_string(kMaxLineBytes) + " bytes: dropped"));
      return;
    }
  }
}

bool ControlChannel::Server::dispatch(Client& c, Clock::time_point now) {
  std::string text = std::move(c.in);
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const auto space = text.find(' ');
  const std::string verb = text.substr(0, space);
  c.argument = space == std::string::npos ? "" : text.substr(space + 1);
  c.loop_by = std::min(now + seconds(kLoopWaitS), c.reply_by);
  try {
    if (verb == "estop" && c.argument.empty()) {
      if (estop_loop_ == nullptr) return finish(c, error_reply("estop: this channel has no loop to stop"));
      estop_loop_->request_estop();  // the loop's next tick latches it
      c.wait = Wait::kEstop;
      return check_wait(c, now);
    }
    if (verb == "status" && c.argument.empty()) return finish(c, status_reply(manager_.snapshot()));
    if (verb == "stop" && c.argument.empty()) {
      manager_.request_stop();
      return finish(c, "{\"ok\":true,\"stopping\":true}");
    }
    if (verb == "switch" && !c.argument.empty()) {
      manager_.switch_to(c.argument);
      c.wait = Wait::kSwitch;
      return check_wait(c, now);
    }
    if (verb == "load" && !c.argument.empty()) {
      c.job = worker_->submit(c.argument, c.reply_by);
      c.wait = Wait::kLoad;
      return true;
    }
  } catch (const std::exception& e) {
    return finish(c, error_reply(e.what()));
  }
  return finish(c, error_reply("unknown request '" + text + "': expected status, stop, estop, switch NAME or load PATH"));
}

bool ControlChannel::Server::check_wait(Client& c, Clock::time_point now) {
  switch (c.wait) {
    case Wait::kRequest:
      if (now < c.request_by) return true;
      return finish(c, error_reply("request not complete within " + seconds_text(deadlines_.request_s) + ": dropped, not applied"));
    case Wait::kEstop:
      if (estop_loop_->estopped())
        return finish(c, "{\"ok\":true,\"estop\":\"latched\",\"tick\":" + std::to_string(estop_loop_->estop_tick()) + "}");
      if (now < c.loop_by) return true;
      return finish(c, "{\"ok\":true,\"estop\":\"pending\"}");  // the loop is between runs: its next tick latches it
    case Wait::kSwitch:
      if (manager_.switch_pending() && now < c.loop_by) return true;
      return finish(c, switch_outcome(c.argument));
    case Wait::kLoad:
      switch (worker_->outcome(*c.job, now)) {
        case LoadWorker::Outcome::kPending:
          return true;
        case LoadWorker::Outcome::kDone:
          return finish(c, c.job->error.empty() ? "{\"ok\":true,\"loaded\":" + json_string(c.job->loaded) + "}"
                                                : error_reply(c.job->error));
        case LoadWorker::Outcome::kTimedOut:
          return finish(c, "{\"ok\":false,\"timed_out\":true,\"error\":" +
                               json_string("load " + c.argument + ": timed out after " + seconds_text(deadlines_.reply_s) +
                                           ", not applied") + "}");
      }
  }
  return false;
}

std::string ControlChannel::Server::switch_outcome(const std::string& name) {
  if (manager_.switch_pending()) return "{\"ok\":true,\"pending\":" + json_string(name) + "}";  // the loop is between runs
  const ControllerManager::Snapshot s = manager_.snapshot();
  if (s.active == name) return "{\"ok\":true,\"active\":" + json_string(name) + "}";
  for (auto e = s.events.rbegin(); e != s.events.rend(); ++e)
    if (e->kind == SwitchKind::kActivateFailed && name == e->to)
      return error_reply("switch " + name + ": refused to activate: " + e->detail);
  return error_reply("switch " + name + ": did not take over (active: " + s.active + ")");
}

// Until the nearest deadline; 1 ms while a client waits for the loop's tick (the loop does
// not signal, and a tick is 2 ms).
int ControlChannel::Server::poll_timeout_ms(Clock::time_point now) const {
  Clock::time_point next = Clock::time_point::max();
  for (const Client& c : clients_) {
    if (c.wait == Wait::kEstop || c.wait == Wait::kSwitch) return 1;
    next = std::min(next, c.wait == Wait::kRequest ? c.request_by : c.reply_by);
  }
  if (next == Clock::time_point::max()) return -1;
  return static_cast<int>(std::clamp<long long>(std::chrono::ceil<std::chrono::milliseconds>(next - now).count(), 0, 60'000));
}

ControlChannel::ControlChannel(ControllerManager& manager, std::string socket_path, ControlLoop* estop_loop,
                               ControlDeadlines deadlines)
    : socket_path_(std::move(socket_path)) {
  control_socket::address_of(socket_path_);
  struct stat st {};
  if (::lstat(socket_path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) throw ResourceError(socket_path_ + ": exists and is not a socket; not replacing it");
    bool live = false;
    try {
      control_request(socket_path_, "status");
      live = true;
    } catch (const std::runtime_error&) {
    }
    if (live) throw ResourceError(socket_path_ + ": another run is serving this control socket");
    ::unlink(socket_path_.c_str());
  }
  const int listen_fd = control_socket::listen_private(socket_path_, kBacklog);
  try {
    server_ = std::make_unique<Server>(manager, estop_loop, deadlines, listen_fd);
  } catch (...) {
    ::unlink(socket_path_.c_str());
    throw;
  }
}

ControlChannel::~ControlChannel() {
  server_.reset();
  ::unlink(socket_path_.c_str());
}

std::uint64_t ControlChannel::refused_peers() const noexcept { return server_->refused.load(); }

}  // namespace purkinje
