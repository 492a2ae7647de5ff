// A planar arm as a URDF: revolute joints about z, each link a uniform rod along its x of the
// given length, its hand the far end of the last link. Gravity (base -z) is normal to the plane.
#pragma once

#include <string>
#include <vector>

#include "config/number_text.hpp"

namespace purkinje::app::testing {

// Links link1..linkN on joints j1..jN (limits +-limit_rad), the hand `hand` welded at the end.
inline std::string planar_arm_urdf(const std::vector<double>& lengths_m, double limit_rad = 2.8,
                                   double mass_kg = 1.0) {
  std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n  <link name=\"base\"/>\n";
  for (std::size_t i = 0; i < lengths_m.size(); ++i) {
    const double l = lengths_m[i], rod = mass_kg * l * l / 12.0;  // a rod's inertia about its middle
    xml += "  <link name=\"link" + std::to_string(i + 1) + "\"><inertial><origin xyz=\"" + number_text(l / 2) +
           " 0 0\" rpy=\"0 0 0\"/><mass value=\"" + number_text(mass_kg) + "\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"" +
           number_text(rod) + "\" iyz=\"0\" izz=\"" + number_text(rod) + "\"/></inertial></link>\n";
  }
  xml += "  <link name=\"hand\"/>\n";
  for (std::size_t i = 0; i < lengths_m.size(); ++i) {
    const std::string parent = i == 0 ? "base" : "link" + std::to_string(i);
    const double x = i == 0 ? 0.0 : lengths_m[i - 1];
    xml += "  <joint name=\"j" + std::to_string(i + 1) + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"link" + std::to_string(i + 1) + "\"/><origin xyz=\"" + number_text(x) +
           " 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/><limit effort=\"20\" lower=\"" + number_text(-limit_rad) +
           "\" upper=\"" + number_text(limit_rad) + "\" velocity=\"3\"/></joint>\n";
  }
  xml += "  <joint name=\"hand_fixed\" type=\"fixed\"><parent link=\"link" + std::to_string(lengths_m.size()) +
         "\"/><child link=\"hand\"/><origin xyz=\"" + number_text(lengths_m.back()) + " 0 0\" rpy=\"0 0 0\"/></joint>\n";
  return xml + "</robot>\n";
}

}  // namespace purkinje::app::testing
