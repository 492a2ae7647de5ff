// A loader reads regular files only: opening a FIFO waits for a writer (forever, if none
// comes) and a device such as /dev/zero never ends. Checked by path, before anything opens it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>

namespace purkinje {

// Empty when `path` is a regular file (following links; its size into `size_bytes`), else what
// it is instead: "a FIFO (named pipe)", "a device", "a folder", "a socket", "missing".
inline std::string not_a_regular_file(const std::string& path, std::uintmax_t* size_bytes = nullptr) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  switch (s.type()) {
    case fs::file_type::regular: {
      const std::uintmax_t size = fs::file_size(path, ec);
      if (size_bytes != nullptr) *size_bytes = ec ? 0 : size;
      return {};
    }
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::character:
    case fs::file_type::block: return "a device";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::socket: return "a socket";
    case fs::file_type::not_found: return "missing";
    default: return "not a regular file";
  }
}

}  // namespace purkinje
