// Runs the built `purkinje` program from the source tree, as a user types it.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "csv_column.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {

struct ProgramResult {
  int exit_code = -1;
  std::string out;
  std::vector<std::string> err_lines;
};

inline std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// `args` after the program name; stderr goes to a file in `dir`, stdout is captured.
inline ProgramResult run_program(const std::string& args, const TempDir& dir) {
  const std::string err = (dir.path() / "stderr.txt").string();
  const std::string cmd = std::string("cd '") + PURKINJE_SOURCE_DIR + "' && '" + PURKINJE_PROGRAM + "' " + args +
                          " 2>'" + err + "'";
  ProgramResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err_lines = lines_of(read_text(err));
  return r;
}

}  // namespace purkinje::app::testing
