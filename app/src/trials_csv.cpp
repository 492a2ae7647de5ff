#include "trials_csv.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace purkinje::app {

TrialsCsv::TrialsCsv(std::string path, std::string task) : path_(std::move(path)), task_(std::move(task)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(path_ + ": cannot create: " + std::strerror(errno));
  std::fprintf(file_, "%s\n", kTrialsCsvHeader);
  std::fflush(file_);
}

TrialsCsv::~TrialsCsv() {
  if (file_ != nullptr) std::fclose(file_);
}

void TrialsCsv::append(std::uint64_t trial, const std::string& controller, const TrialResult& r,
                       std::uint64_t overruns) {
  std::fprintf(file_, "%llu,%s,%s,%.9g,%.9g", static_cast<unsigned long long>(trial), task_.c_str(),
               controller.c_str(), r.mae_rad, r.mae_aligned_rad);
  for (std::size_t j = 0; j < 6; ++j) std::fprintf(file_, ",%.9g", r.mae_joint_rad[j]);
  std::fprintf(file_, ",%.9g,%.9g,%llu,%.4g\n", r.max_abs_err_rad, r.torque_rms_nm,
               static_cast<unsigned long long>(overruns), r.tick_p99_us);
  std::fflush(file_);
}

}  // namespace purkinje::app
