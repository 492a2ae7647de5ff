// Every configuration or usage error the program reports: one line, exit code 2.
#pragma once

#include <stdexcept>

namespace purkinje::app {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace purkinje::app
