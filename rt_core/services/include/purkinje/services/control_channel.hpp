// Commands for a running loop over a Unix socket, for `purkinje ctl --run DIR ...`.
// One request per connection: a line in, one JSON line out.
//   status       -> active controller, loaded ones, switch state, ticks, overruns,
//                   tick compute time p50/p99/max, recent switch events
//   switch NAME  -> waits (up to 1 s) for the loop's tick to take it, then says how it went
//   load PATH    -> loads and configures a plugin off-RT through the manager's loader
//   stop         -> asks the loop to stop
//   estop        -> latches the loop into its hold at its next tick, until the run ends
//                   (waits up to 1 s to say it latched; needs the loop at construction)
// The socket is mode 0600 and a peer of another uid (root aside) is refused (SO_PEERCRED).
// Serves on its own non-RT thread; never touches the loop except through the manager.
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "purkinje/services/controller_manager.hpp"

namespace purkinje {

// The socket file in a run's output folder.
inline constexpr const char* kControlSocketName = "control.sock";

class ControlChannel {
 public:
  // Binds `socket_path` (replacing a stale socket, refusing a live one or any other file)
  // and starts serving. Throws ResourceError naming the path.
  // `estop_loop`: the loop an `estop` latches; null refuses the request.
  ControlChannel(ControllerManager& manager, std::string socket_path, ControlLoop* estop_loop = nullptr);
  // Stops serving and removes the socket file.
  ~ControlChannel();
  ControlChannel(const ControlChannel&) = delete;
  ControlChannel& operator=(const ControlChannel&) = delete;

  const std::string& socket_path() const noexcept { return socket_path_; }
  std::uint64_t refused_peers() const noexcept { return refused_.load(); }

  // The reply to one request line, without the socket (also what the server sends).
  std::string handle(const std::string& line);

 private:
  void serve();
  void serve_one(int client_fd);

  ControllerManager& manager_;
  ControlLoop* estop_loop_ = nullptr;
  std::string socket_path_;
  int listen_fd_ = -1;
  int wake_fd_[2] = {-1, -1};
  std::atomic<std::uint64_t> refused_{0};
  std::thread thread_;
};

// Client: sends `line` to the channel at `socket_path`, returns its JSON reply line. The server
// must run as this process's uid or root and, when `server_pid` > 0, be that process
// (SO_PEERCRED, checked before the request is sent). Throws ResourceError naming the socket
// when it cannot connect, the server is another, or no reply comes.
std::string control_request(const std::string& socket_path, const std::string& line, long server_pid = 0);

}  // namespace purkinje
