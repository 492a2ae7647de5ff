// The exit code of every error type, as the README and app/README.md promise it: 2 when the
// user's input is wrong (a file, a value, a request), 1 when the command failed on the way.
#include <gtest/gtest.h>

#include <stdexcept>

#include "config/exit_code.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::app {
namespace {

TEST(ExitCode, TheInputsErrorsAreUsageErrors) {
  EXPECT_EQ(exit_code_for(ConfigError("task.yaml:3:5: trials: expected a number")), kExitUsage);
  EXPECT_EQ(exit_code_for(ParameterError("controllers.cerebellar.kp: expected a number")), kExitUsage);
  EXPECT_EQ(exit_code_for(PluginError("no controller plugin 'x'")), kExitUsage);
  EXPECT_EQ(exit_code_for(UrdfError("arm.urdf: joint 'e1': no <limit>")), kExitUsage);
  EXPECT_EQ(exit_code_for(SimulationError("ArmConfig.control_period_s must be > 0 s")), kExitUsage);
  EXPECT_EQ(exit_code_for(WeightsFileError("weights.bin: truncated")), kExitUsage);
  EXPECT_EQ(exit_code_for(CheckpointError("progress.txt: bad checksum")), kExitUsage);
  EXPECT_EQ(exit_code_for(RecordingError("log.csv:2: column 3: expected a number")), kExitUsage);
  EXPECT_EQ(exit_code_for(NoSimulatorError("this build has no simulator")), kExitUsage);
  EXPECT_EQ(exit_code_for(SwitchError("switch x: no such controller")), kExitUsage);
  EXPECT_EQ(exit_code_for(RunFolderError("runs/x: in use by another run (pid 12)")), kExitUsage);
}

TEST(ExitCode, FailuresOnTheWayAreRuntimeFailures) {
  EXPECT_EQ(exit_code_for(DdsError("dds_create_participant: out of resources")), kExitFailure);
  EXPECT_EQ(exit_code_for(LoopError("start approach: mode not offered")), kExitFailure);
  EXPECT_EQ(exit_code_for(ResourceError("trials.csv: write failed (disk full?)")), kExitFailure);
  EXPECT_EQ(exit_code_for(std::runtime_error("from a library")), kExitFailure);
  EXPECT_EQ(exit_code_for(std::bad_alloc()), kExitFailure);
}

// The code follows the type, not the place: a step that names itself keeps the error's type.
TEST(ExitCode, ContextAddedOnTheWayKeepsTheType) {
  try {
    try {
      throw UrdfError("baxter.urdf: no joint 'left_e1'");
    } catch (Error& e) {
      e.add_context("config/arm/baxter_left.yaml");
      throw;
    }
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "config/arm/baxter_left.yaml: baxter.urdf: no joint 'left_e1'");
    EXPECT_EQ(exit_code_for(e), kExitUsage);
    EXPECT_NE(dynamic_cast<const UrdfError*>(&e), nullptr);
  }
}

}  // namespace
}  // namespace purkinje::app
