// The text and CSV files a run writes, read back by the tests: lines, and a column by its header.
#pragma once

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace purkinje::app::testing {

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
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
