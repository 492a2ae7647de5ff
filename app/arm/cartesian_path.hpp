// The paper's tasks as hand paths in the arm's base frame: the circle, the eight (a 1:2
// Lissajous figure) and the reaches to targets, sampled every 2 ms. The defaults are the
// authors' Baxter circle (config/trajectories/horizontalCircle_..._position.txt): horizontal,
// radius 0.12 m, 2 s, its centre (0.521385, -0.422713, -0.232946) m the mean of the hand points
// of their 1000 joint samples in left_arm_mount's frame (their _xyz.txt is in Baxter's base frame).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "arm/chain_kinematics.hpp"

namespace purkinje::app {

enum class PathShape { kCircle, kEight, kTargets };

inline constexpr Vec3 kPaperCentreM = {0.521385, -0.422713, -0.232946};
// The authors' eight, found the same way (eightTrajectory_..._position.txt): 8 mm from the circle's.
inline constexpr Vec3 kPaperEightCentreM = {0.515634, -0.428821, -0.233197};
inline constexpr double kPaperRadiusM = 0.12;
inline constexpr double kPaperPeriodS = 2.0;

struct PathSpec {
  PathShape shape = PathShape::kCircle;
  Vec3 centre_m = kPaperCentreM;
  double radius_m = kPaperRadiusM;
  std::string plane = "xy";  // the path's two axes, the first (u) and the second (v)
  double period_s = kPaperPeriodS;  // one trial: a lap, or out to one target and back
  double sample_period_s = 0.002;
  std::vector<Vec3> targets_m;      // kTargets: one movement each, from the centre
  // The hand at the start pose: the figure is turned in its plane so its first point is the one
  // nearest the hand (none, or the hand on the centre's normal: unturned).
  std::optional<Vec3> start_hand_m;
};

struct CartesianPath {
  std::vector<Vec3> points_m;  // segments back to back
  std::size_t samples_per_segment = 0;
  std::size_t segments = 1;
};

// With (u', v') the plane's axes turned by the start hand's angle (above):
// Circle: c + r (cos a u' + sin a v'), a = pi + 2 pi t / T (the authors' sense, counter-clockwise about u x v).
// Eight: c - r/2 sin(4 pi t / T) u' - r cos(2 pi t / T) v' (the authors' eight as their joint file
// draws it in the URDF's frame: its long axis v', the first lobe on -u').
// Targets: to each target in T/2 and back in T/2, each a minimum-jerk profile.
// Throws ConfigError on a plane other than xy, xz, yz, a period that is not a whole number of
// samples, or targets without a target.
CartesianPath make_cartesian_path(const PathSpec& spec);

// A file of targets: x y z (m, base frame) per line. Throws ConfigError naming file and line.
std::vector<Vec3> load_targets(const std::string& path);

}  // namespace purkinje::app
