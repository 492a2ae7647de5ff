// A second arm, as a new user makes it: hexa6 (config/arms/hexa6/, six joints, not Baxter) from
// its URDF by `arm init`, the paper's circle by `trajectory`, then a few trials of the position
// controller and of the cerebellum, one micro-complex per joint (docs/your-arm.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "arm/arm_init.hpp"
#include "arm/trajectory_command.hpp"
#include "csv_column.hpp"
#include "run/run_options.hpp"
#include "run/run_task.hpp"
#include "temp_dir.hpp"

namespace purkinje::app {
namespace {

using testing::TempDir;
using testing::trials_column;

const std::string kHexa6 = std::string(PURKINJE_SOURCE_DIR) + "/config/arms/hexa6/";

int run(const std::string& task, const std::string& controller, int trials, const std::filesystem::path& out) {
  RunOptions o;
  o.task_path = task;
  o.controller = controller;
  o.trials = trials;
  o.out_dir = out.string();
  o.telemetry = TelemetryMode::kNone;
  return run_task(o);
}

TEST(SecondArm, Hexa6FromItsUrdfTracksThePapersCircleAndTheCerebellumRunsOnItsSixJoints) {
  TempDir dir;
  ArmInitOptions arm;
  arm.urdf_path = kHexa6 + "hexa6.urdf";
  arm.base_link = "base_link";
  arm.tip_link = "tool";
  arm.stiffness_nm_per_rad = {800, 800, 500, 250, 250, 250};  // docs/your-arm.md's command
  arm.out_path = (dir.path() / "arm.yaml").string();
  ASSERT_EQ(arm_init(arm), 0);

  TrajectoryOptions circle;
  circle.shape = "circle";
  circle.arm_path = arm.out_path;
  circle.path.centre_m = {0.47, 0.03, 0.285};  // 0.12 m behind the hand at the start pose
  circle.start_rad = {0, 0.6, 1.2, 0.8, 1.2, 0.6};
  circle.out_dir = (dir.path() / "tasks").string();
  ASSERT_EQ(trajectory_command(circle), 0);
  const std::string task = (dir.path() / "tasks" / "circle.yaml").string();

  // A position loop tracks it as one does: within the factory baseline's circle MAE, 0.077 rad
  // (the paper's Table III); measured 0.019-0.021 rad.
  ASSERT_EQ(run(task, "position", 2, dir.path() / "position"), 0);
  for (double mae : trials_column(dir.path() / "position" / "trials.csv", "mae_rad")) EXPECT_LT(mae, 0.077);

  // The cerebellum from scratch: six micro-complexes, every torque within the arm's limits, the
  // error of an untrained network (the paper's initial stage, 0.115-0.165 rad) and no worse than
  // the arm left to fall under gravity could make it (below 1 rad on average).
  ASSERT_EQ(run(task, "cerebellar", 2, dir.path() / "cerebellar"), 0);
  const std::vector<double> maes = trials_column(dir.path() / "cerebellar" / "trials.csv", "mae_aligned_rad");
  ASSERT_EQ(maes.size(), 2u);
  for (double mae : maes) {
    EXPECT_GT(mae, 0.077);  // not yet learnt: worse than the position loop's bound above
    EXPECT_LT(mae, 1.0);
  }
}

}  // namespace
}  // namespace purkinje::app
