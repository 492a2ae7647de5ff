// `purkinje ctl --run DIR ...`: the client side of a run's control socket (control_channel.hpp).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/exit_code.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_folder.hpp"
#include "tools/commands.hpp"

namespace purkinje::app {

namespace {

constexpr const char* kUsage = "expected status, stop, estop, switch NAME or load PATH";

// The reply's verdict; the channel writes `"ok":true` or `"ok":false` first.
bool reply_ok(const std::string& reply) { return reply.rfind("{\"ok\":true", 0) == 0; }

}  // namespace

int control_run(const std::string& run_dir, const std::vector<std::string>& words) {
  const std::string verb = words.empty() ? "" : words.front();
  const bool takes_argument = verb == "switch" || verb == "load";
  if ((verb != "status" && verb != "stop" && verb != "estop" && !takes_argument) || words.size() != (takes_argument ? 2u : 1u)) {
    std::string got;
    for (const std::string& w : words) got += (got.empty() ? "" : " ") + w;
    return report_error(ConfigError(std::string(kUsage) + ", got '" + got + "'"), "ctl: ");
  }
  std::string line = verb;
  if (takes_argument) {
    // A relative plugin path means the caller's folder, not the run's.
    const std::string& a = words[1];
    const bool is_path = a.find('/') != std::string::npos || (a.size() > 3 && a.compare(a.size() - 3, 3, ".so") == 0);
    const std::string argument = verb == "load" && is_path ? std::filesystem::absolute(a).string() : a;
    line += " " + argument;
  }
  const std::string socket = (std::filesystem::path(run_dir) / kControlSocketName).string();
  std::error_code ec;
  if (!std::filesystem::is_socket(socket, ec)) {
    return report_error(ResourceError("no run at " + run_dir + " (no " + kControlSocketName +
                                      " there: is `purkinje run --out " + run_dir + "` running?)"), "ctl: ");
  }
  std::string reply;
  try {
    // Only the run holding the folder may answer: its pid is in run.lock (run_folder.hpp).
    reply = control_request(socket, line, run_folder_pid(run_dir));
  } catch (const std::exception& e) {
    return report_error(e, "ctl: ");
  }
  std::printf("%s\n", reply.c_str());
  return reply_ok(reply) ? 0 : 1;
}

}  // namespace purkinje::app
