#include "arm/arm_cli.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "arm/arm_init.hpp"
#include "arm/trajectory_command.hpp"
#include "config/exit_code.hpp"

namespace purkinje::app {
namespace {

void add_arm_init(CLI::App& arm) {
  auto o = std::make_shared<ArmInitOptions>();
  CLI::App* cmd = arm.add_subcommand("init", "An arm file for the chain between two links of a URDF (docs/your-arm.md)");
  cmd->add_option("urdf", o->urdf_path, "The robot's URDF")->required();
  cmd->add_option("--base", o->base_link, "The chain's root link (its frame is the world)")->required();
  cmd->add_option("--tip", o->tip_link, "The chain's last link (the hand)")->required();
  auto* sea = cmd->add_option("--sea", o->stiffness_nm_per_rad,
                              "Series spring stiffness, N m/rad: one for all joints or one per joint (0: rigid)");
  auto* rigid = cmd->add_flag("--rigid", o->rigid, "No springs: stiffness 0 on every joint (the default)");
  sea->excludes(rigid);
  cmd->add_option("--out", o->out_path, "The arm file to write")->required();
  cmd->callback([o] { exit_with(arm_init(*o)); });
}

void add_trajectory_shape(CLI::App& trajectory, const std::string& shape, PathShape kind, const std::string& what) {
  auto o = std::make_shared<TrajectoryOptions>();
  o->shape = shape;
  o->path.shape = kind;
  o->path.centre_m = kind == PathShape::kEight ? kPaperEightCentreM : kPaperCentreM;
  auto centre = std::make_shared<std::vector<double>>();
  CLI::App* cmd = trajectory.add_subcommand(shape, what);
  cmd->add_option("--arm", o->arm_path, "The arm file (purkinje arm init)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--centre", *centre, "The path's centre (the reaches' start), x y z in m, base frame (default: the paper's)")
      ->expected(3);
  cmd->add_option("--radius", o->path.radius_m, "Circle radius; the eight's half-length (m; default 0.12)");
  cmd->add_option("--plane", o->path.plane, "The path's plane")->check(CLI::IsMember({"xy", "xz", "yz"}));
  cmd->add_option("--period", o->path.period_s, "One trial (s; default 2)");
  if (kind == PathShape::kTargets)
    cmd->add_option("--targets", o->targets_path, "Targets, x y z (m) per line")->required()->check(CLI::ExistingFile);
  cmd->add_option("--start", o->start_rad, "Start pose, one angle per joint (rad; default: the middle of the limits)");
  cmd->add_option("--out", o->out_dir, "Folder for the task and its files")->required();
  cmd->callback([o, centre] {
    if (!centre->empty()) o->path.centre_m = {(*centre)[0], (*centre)[1], (*centre)[2]};
    exit_with(trajectory_command(*o));
  });
}

}  // namespace

void add_arm_commands(CLI::App& app) {
  CLI::App* arm = app.add_subcommand("arm", "Bring your own arm: an arm file from a URDF");
  arm->require_subcommand(1);
  add_arm_init(*arm);
  CLI::App* trajectory = app.add_subcommand("trajectory", "The paper's tasks for an arm, by inverse kinematics (docs/your-arm.md)");
  trajectory->require_subcommand(1);
  add_trajectory_shape(*trajectory, "circle", PathShape::kCircle, "The paper's circle (default: Baxter's, r 0.12 m, 2 s)");
  add_trajectory_shape(*trajectory, "eight", PathShape::kEight, "The paper's figure eight");
  add_trajectory_shape(*trajectory, "targets", PathShape::kTargets, "Reaches from the centre to each target and back");
}

}  // namespace purkinje::app
