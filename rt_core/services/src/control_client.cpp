// `control_request`: the client side of the control channel.
#include <sys/socket.h>
#include <unistd.h>

#include "control_socket.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

using control_socket::errno_text;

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

}  // namespace

std::string control_request(const std::string& socket_path, const std::string& line, long server_pid) {
  const auto deadline = control_socket::Clock::now() + std::chrono::duration_cast<control_socket::Clock::duration>(
                                                           std::chrono::duration<double>(kControlClientWaitS));
  const sockaddr_un address = control_socket::address_of(socket_path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ResourceError(socket_path + ": cannot make a socket: " + errno_text());
  // Bounds connect and send; the reply has the deadline.
  const timeval tv{static_cast<time_t>(kControlClientWaitS), 0};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  std::string reply;
  std::string failure;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0)
    failure = "cannot connect (is the run still going?): " + errno_text();
  else if (const std::string other = other_server(fd, server_pid); !other.empty())
    failure = other;
  else if (!control_socket::send_all(fd, line + "\n"))
    failure = "cannot send the request: " + errno_text();
  else if (!control_socket::read_line_by(fd, reply, deadline))
    failure = "no reply within " + std::to_string(static_cast<int>(kControlClientWaitS)) + " s";
  ::close(fd);
  if (!failure.empty()) throw ResourceError(socket_path + ": " + failure);
  return reply;
}

}  // namespace purkinje
