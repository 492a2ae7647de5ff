// The tools' command lines (CLI11), registered by main: plugins, bench dds|cerebellum|sim|loop,
// soak, ctl, and with the simulator sim-robot and validate-dynamics.
#pragma once

namespace CLI {
class App;
}

namespace purkinje::app {

void add_tools_commands(CLI::App& app);

}  // namespace purkinje::app
