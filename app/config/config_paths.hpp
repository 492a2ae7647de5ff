// Where the program finds its configuration folder: ./config when run from the source tree,
// else the source tree it was built from, else (copied to a board) <exe>/../share/purkinje/config
// as `cmake --install` lays it out.
#pragma once

#include <string>

namespace purkinje::app {

// `relative` (e.g. "arm/baxter_left.yaml") in the first of those folders that holds it.
std::string config_file(const std::string& relative);

std::string default_arm_file();
std::string default_urdf_file();
std::string default_dds_file();
// The folder that holds default_arm_file() (config/), and the circle task in it.
std::string config_dir();
std::string default_task_file();

}  // namespace purkinje::app
