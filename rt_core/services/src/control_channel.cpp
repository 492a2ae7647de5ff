#include "purkinje/services/control_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

#include "purkinje/json/json_string.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

constexpr std::size_t kMaxLineBytes = 4096;
constexpr int kPeerTimeoutS = 1;
constexpr int kClientTimeoutS = 5;
constexpr double kSwitchWaitS = 1.0;

std::string errno_text() { return std::strerror(errno); }

sockaddr_un socket_address(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(address.sun_path))
    throw ConfigError(path + ": control socket path: expected 1.." + std::to_string(sizeof(address.sun_path) - 1) +
                             " characters, got " + std::to_string(path.size()) + " (use a shorter --out folder)");
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
}

void set_timeouts(int fd, int seconds) {
  const timeval tv{seconds, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
}

bool send_all(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// Up to the first newline (not included); false on EOF before any byte, timeout or overflow.
bool read_line(int fd, std::string& line) {
  line.clear();
  char buffer[512];
  while (line.size() <= kMaxLineBytes) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return !line.empty();
    line.append(buffer, static_cast<std::size_t>(n));
    if (const auto end = line.find('\n'); end != std::string::npos) {
      line.resize(end);
      return true;
    }
  }
  return false;
}


std::string json_number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

bool wait_estop_latched(const ControlLoop& loop, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!loop.estopped()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// Why the server on `fd` is not the one a client may trust ("" when it is): another uid than
// ours or root's, or another process than `server_pid` (when > 0).
std::string other_server(int fd, long server_pid) {
  ucred peer{};
  socklen_t size = sizeof(peer);
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &peer, &size) != 0) return "cannot read the server's credentials: " + errno_text();
  if (peer.uid != ::geteuid() && peer.uid != 0)
    return "served by uid " + std::to_string(peer.uid) + ", expected " + std::to_string(::geteuid()) +
           " (yours) or root: not trusting it";
  if (server_pid > 0 && peer.pid != server_pid)
    return "served by pid " + std::to_string(peer.pid) + ", expected pid " + std::to_string(server_pid) +
           " (the run's): not trusting it";
  return "";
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

}  // namespace

ControlChannel::ControlChannel(ControllerManager& manager, std::string socket_path, ControlLoop* estop_loop)
    : manager_(manager), estop_loop_(estop_loop), socket_path_(std::move(socket_path)) {
  const sockaddr_un address = socket_address(socket_path_);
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

  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw ResourceError(socket_path_ + ": cannot make a socket: " + errno_text());
  // Connecting needs write permission on the file, so with the usual umask nobody else can
  // connect even before the chmod; SO_PEERCRED catches the rest.
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      ::chmod(socket_path_.c_str(), S_IRUSR | S_IWUSR) != 0 || ::listen(listen_fd_, 8) != 0 ||
      ::pipe2(wake_fd_, O_CLOEXEC | O_NONBLOCK) != 0) {
    const std::string why = errno_text();
    ::close(listen_fd_);
    ::unlink(socket_path_.c_str());
    throw ResourceError(socket_path_ + ": cannot serve the control socket: " + why);
  }
  thread_ = std::thread([this] { serve(); });
}

ControlChannel::~ControlChannel() {
  const char byte = 0;
  if (::write(wake_fd_[1], &byte, 1) < 0) {
  }  // the pipe is empty and non-blocking: this cannot fail in practice
  thread_.join();
  ::close(listen_fd_);
  ::close(wake_fd_[0]);
  ::close(wake_fd_[1]);
  ::unlink(socket_path_.c_str());
}

void ControlChannel::serve() {
  pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {wake_fd_[0], POLLIN, 0}};
  for (;;) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0) return;
    if ((fds[0].revents & POLLIN) == 0) continue;
    const int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    serve_one(client);
    ::close(client);
  }
}

void ControlChannel::serve_one(int client_fd) {
  set_timeouts(client_fd, kPeerTimeoutS);
  ucred peer{};
  socklen_t size = sizeof(peer);
  if (::getsockopt(client_fd, SOL_SOCKET, SO_PEERCRED, &peer, &size) != 0 ||
      (peer.uid != ::geteuid() && peer.uid != 0)) {
    refused_.fetch_add(1);
    send_all(client_fd, error_reply("permission denied: the control socket serves its owner only") + "\n");
    return;
  }
  std::string line;
  if (!read_line(client_fd, line)) return;
  send_all(client_fd, handle(line) + "\n");
}

std::string ControlChannel::handle(const std::string& line) {
  std::string text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const auto space = text.find(' ');
  const std::string verb = text.substr(0, space);
  const std::string argument = space == std::string::npos ? "" : text.substr(space + 1);
  try {
    if (verb == "status" && argument.empty()) return status_reply(manager_.snapshot());
    if (verb == "switch" && !argument.empty()) {
      manager_.switch_to(argument);
      if (!manager_.wait_switch_done(kSwitchWaitS))
        return "{\"ok\":true,\"pending\":" + json_string(argument) + "}";  // the loop is between runs
      const ControllerManager::Snapshot s = manager_.snapshot();
      if (s.active == argument) return "{\"ok\":true,\"active\":" + json_string(argument) + "}";
      for (auto e = s.events.rbegin(); e != s.events.rend(); ++e)
        if (e->kind == SwitchKind::kActivateFailed && argument == e->to)
          return error_reply("switch " + argument + ": refused to activate: " + e->detail);
      return error_reply("switch " + argument + ": did not take over (active: " + s.active + ")");
    }
    if (verb == "load" && !argument.empty()) return "{\"ok\":true,\"loaded\":" + json_string(manager_.load(argument)) + "}";
    if (verb == "estop" && argument.empty()) {
      if (estop_loop_ == nullptr) return error_reply("estop: this channel has no loop to stop");
      estop_loop_->request_estop();
      if (!wait_estop_latched(*estop_loop_, kSwitchWaitS))
        return "{\"ok\":true,\"estop\":\"pending\"}";  // the loop is between runs: its next tick latches it
      return "{\"ok\":true,\"estop\":\"latched\",\"tick\":" + std::to_string(estop_loop_->estop_tick()) + "}";
    }
    if (verb == "stop" && argument.empty()) {
      manager_.request_stop();
      return "{\"ok\":true,\"stopping\":true}";
    }
  } catch (const std::exception& e) {
    return error_reply(e.what());
  }
  return error_reply("unknown request '" + text + "': expected status, stop, estop, switch NAME or load PATH");
}

std::string control_request(const std::string& socket_path, const std::string& line, long server_pid) {
  const sockaddr_un address = socket_address(socket_path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ResourceError(socket_path + ": cannot make a socket: " + errno_text());
  set_timeouts(fd, kClientTimeoutS);
  std::string reply;
  std::string failure;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0)
    failure = "cannot connect (is the run still going?): " + errno_text();
  else if (const std::string other = other_server(fd, server_pid); !other.empty())
    failure = other;
  else if (!send_all(fd, line + "\n"))
    failure = "cannot send the request: " + errno_text();
  else if (!read_line(fd, reply))
    failure = "no reply";
  ::close(fd);
  if (!failure.empty()) throw ResourceError(socket_path + ": " + failure);
  return reply;
}

}  // namespace purkinje
