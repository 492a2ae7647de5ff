// A stage's controller configured before any stage starts, as its `purkinje run` will configure
// it (the task's arm, trajectory and `controllers.<name>` block): a parameter the plugin does not
// take, of the wrong kind or out of its range fails the experiment's check, not the stage. What
// configuring it made resident is the stage's memory need beside the program's own. Off-RT.
#pragma once

#include <cstdint>
#include <string>

#include "config/task_config.hpp"

namespace purkinje::app {

struct StageCheck {
  bool configured = false;             // false: no simulator in this build, the controller was not tried
  std::uint64_t controller_bytes = 0;  // resident growth while the controller was configured
};

// `task` as load_task read it; `controller` empty: the task's own. Throws ConfigError (its
// trajectory's, or the plugin's refusal naming `controllers.<name>.<key>`).
StageCheck check_stage_controller(const TaskConfig& task, const std::string& controller);

}  // namespace purkinje::app
