// The arm room's command lines (CLI11), registered by main: `arm init` (and `trajectory`).
#pragma once

namespace CLI {
class App;
}

namespace purkinje::app {

void add_arm_commands(CLI::App& app);

}  // namespace purkinje::app
