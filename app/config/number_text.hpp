// A number as the text the project's own files carry (task, arm and trajectory files written for
// the loaders to read back): printf's %.*g, `digits` significant digits.
#pragma once

#include <cstdio>
#include <string>

namespace purkinje::app {

inline std::string number_text(double x, int digits = 9) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, x);
  return text;
}

}  // namespace purkinje::app
