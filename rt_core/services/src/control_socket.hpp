// What the control channel's server and its client share: the socket address, whole sends,
// a line read by a deadline, and the bind that never exposes the socket to others.
#pragma once

#include <sys/un.h>

#include <chrono>
#include <string>

namespace purkinje::control_socket {

using Clock = std::chrono::steady_clock;

// A request or reply line longer than this is refused.
inline constexpr std::size_t kMaxLineBytes = 4096;

std::string errno_text();
// Throws ConfigError naming `path` when it does not fit a socket address.
sockaddr_un address_of(const std::string& path);
// Sends all of `text` on a blocking socket (its send timeout bounds each call).
bool send_all(int fd, const std::string& text);
// Up to the first newline (not included), by `deadline` whatever the peer trickles; false on
// EOF before any byte, the deadline or an overlong line.
bool read_line_by(int fd, std::string& line, Clock::time_point deadline);
// A listening socket at `path` (which must not exist), mode 0600 from the start: bound inside
// a fresh 0700 folder beside it, then renamed into place. Throws ResourceError naming `path`.
int listen_private(const std::string& path, int backlog);

}  // namespace purkinje::control_socket
