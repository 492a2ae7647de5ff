// `purkinje run`: its command line (CLI11), registered by main.
#pragma once

namespace CLI {
class App;
}

namespace purkinje::app {

void add_run_commands(CLI::App& app);

}  // namespace purkinje::app
