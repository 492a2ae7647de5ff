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

// A name that becomes part of a file name and a CSV cell (a task's, a controller's): letters,
// digits, `_`, `-`, `.`, not starting with `.` or `-`, at most 64 characters. A comma or a line
// break would split trials.csv's row, a `/` or `..` would write outside runs/.
inline constexpr const char* kSafeNameForm =
    "1 to 64 letters, digits, '_', '-' or '.', not starting with '.' or '-'";
inline bool is_safe_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.' || name[0] == '-') return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

}  // namespace purkinje::app
