// The stages' CSV files (trials.csv, forces.csv) as columns of numbers, and the mean +- sd the
// report's tables give. A cell that is not a number (task, controller) reads as NaN.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace purkinje::app {

class CsvColumns {
 public:
  CsvColumns() = default;
  // An absent file gives no rows (a stage that failed early).
  explicit CsvColumns(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line)) return;
    std::vector<std::string> names;
    {
      std::istringstream header(line);
      for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
    }
    std::vector<std::vector<double>> cols(names.size());
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string cell;
      for (std::size_t c = 0; c < names.size(); ++c) {
        if (!std::getline(row, cell, ',')) cell.clear();
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        cols[c].push_back(end != cell.c_str() ? x : std::nan(""));
      }
      ++rows_;
    }
    for (std::size_t c = 0; c < names.size(); ++c) columns_[names[c]] = std::move(cols[c]);
  }
  std::size_t rows() const { return rows_; }
  // Empty when the column is absent.
  const std::vector<double>& column(const std::string& name) const {
    static const std::vector<double> none;
    auto it = columns_.find(name);
    return it == columns_.end() ? none : it->second;
  }

 private:
  std::map<std::string, std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 for one value
  std::size_t n = 0;
};

// Over rows [first, last) of `v` (clipped to its size); n = 0 when none.
inline MeanSd mean_sd(const std::vector<double>& v, std::uint64_t first, std::uint64_t last) {
  MeanSd r;
  if (last > v.size()) last = v.size();
  if (first >= last) return r;
  double sum = 0.0;
  for (std::uint64_t i = first; i < last; ++i) sum += v[i];
  r.n = last - first;
  r.mean = sum / static_cast<double>(r.n);
  double sq = 0.0;
  for (std::uint64_t i = first; i < last; ++i) sq += (v[i] - r.mean) * (v[i] - r.mean);
  r.sd = r.n > 1 ? std::sqrt(sq / static_cast<double>(r.n - 1)) : 0.0;
  return r;
}

}  // namespace purkinje::app
