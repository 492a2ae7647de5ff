// Runs the built `purkinje` program from the source tree, as a user types it.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace purkinje::app::testing {

struct ProgramResult {
  int exit_code = -1;
  std::string out;
  std::vector<std::string> err_lines;
};

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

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

// One column of a CSV file (trials.csv, telemetry.csv), by header name, as text; empty when absent.
inline std::vector<std::string> csv_column(const std::filesystem::path& csv, const std::string& column) {
  const std::vector<std::string> rows = lines_of(read_text(csv));
  std::vector<std::string> values;
  if (rows.empty()) return values;
  std::size_t index = 0;
  bool found = false;
  {
    std::istringstream header(rows[0]);
    for (std::string cell; std::getline(header, cell, ','); ++index)
      if (cell == column) {
        found = true;
        break;
      }
  }
  if (!found) return values;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::istringstream in(rows[i]);
    std::string cell;
    for (std::size_t c = 0; c <= index && std::getline(in, cell, ','); ++c) {
    }
    values.push_back(cell);
  }
  return values;
}

// One column of trials.csv, by header name, as numbers.
inline std::vector<double> trials_column(const std::filesystem::path& trials_csv, const std::string& column) {
  std::vector<double> values;
  for (const std::string& cell : csv_column(trials_csv, column)) values.push_back(std::stod(cell));
  return values;
}

}  // namespace purkinje::app::testing
