#include "control_socket.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "purkinje/types/error.hpp"

namespace purkinje::control_socket {

std::string errno_text() { return std::strerror(errno); }

sockaddr_un address_of(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(address.sun_path))
    throw ConfigError(path + ": control socket path: expected 1.." + std::to_string(sizeof(address.sun_path) - 1) +
                      " characters, got " + std::to_string(path.size()) + " (use a shorter --out folder)");
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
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

bool read_line_by(int fd, std::string& line, Clock::time_point deadline) {
  line.clear();
  char buffer[512];
  while (line.size() <= kMaxLineBytes) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), MSG_DONTWAIT);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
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

namespace {

// The run holds its folder's lock, so nothing should take the name meanwhile; if something
// did, it is refused rather than replaced (a filesystem without the flag falls back).
bool rename_no_replace(const std::string& from, const std::string& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
  struct stat st {};
  return errno == EINVAL && ::lstat(to.c_str(), &st) != 0 && ::rename(from.c_str(), to.c_str()) == 0;
}

// A staging folder a dead server left (killed between mkdtemp and rmdir): the caller holds the
// run folder's lock, so no live server stages there now.
void remove_stale_staging(const std::filesystem::path& parent) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 10 || name.compare(0, 4, ".ctl") != 0 || !entry.is_directory(ec) || entry.is_symlink(ec)) continue;
    ::unlink((entry.path() / "s").c_str());
    ::rmdir(entry.path().c_str());
  }
}

}  // namespace

int listen_private(const std::string& path, int backlog) {
  address_of(path);
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  remove_stale_staging(parent.empty() ? std::filesystem::path(".") : parent);
  std::string folder = ((parent.empty() ? std::filesystem::path(".") : parent) / ".ctlXXXXXX").string();
  if (::mkdtemp(folder.data()) == nullptr)  // mode 0700: nobody else reaches what is inside
    throw ResourceError(path + ": cannot make a private folder beside it: " + errno_text());
  const std::string staged = folder + "/s";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  std::string failure;
  try {
    const sockaddr_un staged_address = address_of(staged);
    if (fd < 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&staged_address), sizeof(staged_address)) != 0 ||
        ::chmod(staged.c_str(), S_IRUSR | S_IWUSR) != 0 || ::listen(fd, backlog) != 0 ||
        !rename_no_replace(staged, path))
      failure = "cannot serve the control socket: " + errno_text();
  } catch (const ConfigError&) {
    failure = "control socket path: too long to stage beside it (use a shorter --out folder)";
  }
  ::unlink(staged.c_str());  // gone already when the rename succeeded
  ::rmdir(folder.c_str());
  if (failure.empty()) return fd;
  if (fd >= 0) ::close(fd);
  throw ResourceError(path + ": " + failure);
}

}  // namespace purkinje::control_socket
