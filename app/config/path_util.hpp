// Paths in a configuration file are relative to that file's folder.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace purkinje::app {

inline std::string resolve_relative_to(const std::string& file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

// A name the OS rejects (too long, bad component) is not a file, not a filesystem_error.
inline bool is_existing_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace purkinje::app
