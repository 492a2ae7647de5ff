// Paths in a configuration file are relative to that file's folder.
#pragma once

#include <filesystem>
#include <string>

namespace purkinje::app {

inline std::string resolve_relative_to(const std::string& file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

}  // namespace purkinje::app
