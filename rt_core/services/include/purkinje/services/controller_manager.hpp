// The non-RT side of switching: a registry of configured controllers by name, switch and
// fallback requests handed to the loop through its atomic slots, and the loop's events and
// published status gathered for a status reply. Thread-safe through a mutex, which is fine:
// the RT thread never calls it. Destroy it only after the loop stopped running.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "purkinje/loop/control_loop.hpp"
#include "purkinje/loop/switch_event.hpp"
#include "purkinje/services/plugin_loader.hpp"

namespace purkinje {

class ControllerManager {
 public:
  // Loads and configures a plugin off-RT (the app knows the arm and task it is for).
  using Loader = std::function<LoadedController(const std::string& path)>;

  struct Snapshot {
    std::string active;    // "" when the loop holds by itself
    std::string fallback;  // "" when none
    std::vector<std::string> loaded;
    bool switch_pending = false;
    bool loop_published = false;  // false until the loop ran a first tick batch
    LoopStatus loop;
    std::uint64_t events_total = 0;
    std::vector<SwitchEvent> events;  // the most recent, oldest first
  };

  static constexpr std::size_t kEventHistory = 32;

  explicit ControllerManager(ControlLoop& loop) : loop_(loop) {}

  // Register under `name`; throws SwitchError when it is empty or taken.
  void add(const std::string& name, Controller& controller);       // not owned
  std::string add(LoadedController controller);                     // owned; named after the plugin
  void set_loader(Loader loader);
  // Loads PATH through the loader and registers it; returns its name. Throws what the
  // loader throws, or SwitchError when no loader was set.
  std::string load(const std::string& path);
  // The same, but registered only if `commit()` (called once the loader returned) says so;
  // otherwise the controller is unloaded and "" returned: a request whose client was told it
  // timed out must not take effect afterwards.
  std::string load_if(const std::string& path, const std::function<bool()>& commit);

  // Throws SwitchError naming an unknown controller, or with the
  // loop's reason when it refuses. The switch happens at the loop's next tick.
  void switch_to(const std::string& name);
  // Waits up to `timeout_s` for the loop to act on the last request; false if it has not.
  bool wait_switch_done(double timeout_s) const;
  bool switch_pending() const noexcept { return loop_.switch_pending(); }
  void set_fallback(const std::string& name);
  void request_stop();
  bool stop_requested() const;

  Controller* find(const std::string& name) const;  // null when unknown
  std::string active_name() const;
  // Drains the loop's events into the history, then copies everything out.
  Snapshot snapshot();

 private:
  struct Entry {
    std::string name;
    Controller* controller = nullptr;
    std::unique_ptr<LoadedController> owned;
  };

  void add_locked(Entry entry);
  const Entry* find_locked(const std::string& name) const;
  std::string name_of_locked(const Controller* controller) const;
  void drain_events_locked();

  ControlLoop& loop_;
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  Loader loader_;
  std::deque<SwitchEvent> history_;
  std::uint64_t events_total_ = 0;
  bool stop_requested_ = false;
};

}  // namespace purkinje
