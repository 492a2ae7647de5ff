// Commands for a running loop over a Unix socket, for `purkinje ctl --run DIR ...`.
// One request per connection: a line in, one JSON line out.
//   status       -> active controller, loaded ones, switch state, ticks, overruns,
//                   tick compute time p50/p99/max, recent switch events
//   switch NAME  -> waits (up to 1 s) for the loop's tick to take it, then says how it went
//   load PATH    -> loads and configures a plugin on the channel's worker thread, through the
//                   manager's loader; registered only if its reply is still awaited
//   stop         -> asks the loop to stop
//   estop        -> latches the loop into its hold at its next tick, until the run ends
//                   (waits up to 1 s to say it latched; needs the loop at construction)
// The socket is mode 0600 from its creation and a peer of another uid (root aside) is refused
// (SO_PEERCRED). One non-RT thread serves every client at once (poll), none can hold it: an
// `estop` sets the loop's flag the moment its line is read, never queued behind another
// request; a request must arrive whole by its deadline; a reply not ready by its deadline
// says "timed out, not applied" and the request never takes effect. Never touches the loop
// except through the manager and the loop's e-stop flag.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "purkinje/services/controller_manager.hpp"

namespace purkinje {

// The socket file in a run's output folder.
inline constexpr const char* kControlSocketName = "control.sock";

// What a client is given, counted from its connection: the whole request line within
// `request_s`, the reply within `reply_s` (only a `load` comes near it).
struct ControlDeadlines {
  double request_s = 1.0;
  double reply_s = 8.0;
};

// How long `control_request` waits for a reply in all: past the server's reply deadline, so a
// client hears the server's verdict rather than giving up first.
inline constexpr double kControlClientWaitS = 10.0;

class ControlChannel {
 public:
  // Binds `socket_path` (replacing a stale socket, refusing a live one or any other file)
  // and starts serving. Throws ResourceError naming the path.
  // `estop_loop`: the loop an `estop` latches; null refuses the request.
  ControlChannel(ControllerManager& manager, std::string socket_path, ControlLoop* estop_loop = nullptr,
                 ControlDeadlines deadlines = {});
  // Stops serving (waiting for a load under way) and removes the socket file.
  ~ControlChannel();
  ControlChannel(const ControlChannel&) = delete;
  ControlChannel& operator=(const ControlChannel&) = delete;

  const std::string& socket_path() const noexcept { return socket_path_; }
  std::uint64_t refused_peers() const noexcept;

 private:
  class Server;  // the serving thread and its clients (control_channel.cpp)
  std::string socket_path_;
  std::unique_ptr<Server> server_;
};

// Client: sends `line` to the channel at `socket_path`, returns its JSON reply line. The server
// must run as this process's uid or root and, when `server_pid` > 0, be that process
// (SO_PEERCRED, checked before the request is sent). Throws ResourceError naming the socket
// when it cannot connect, the server is another, or no reply comes within kControlClientWaitS.
std::string control_request(const std::string& socket_path, const std::string& line, long server_pid = 0);

}  // namespace purkinje
