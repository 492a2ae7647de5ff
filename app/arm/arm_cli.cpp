#include "arm/arm_cli.hpp"

#include <CLI/CLI.hpp>

#include <memory>

#include "arm/arm_init.hpp"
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

}  // namespace

void add_arm_commands(CLI::App& app) {
  CLI::App* arm = app.add_subcommand("arm", "Bring your own arm: an arm file from a URDF");
  arm->require_subcommand(1);
  add_arm_init(*arm);
}

}  // namespace purkinje::app
