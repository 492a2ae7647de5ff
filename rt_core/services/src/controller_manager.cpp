#include "purkinje/services/controller_manager.hpp"

#include "purkinje/types/error.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>

namespace purkinje {

void ControllerManager::add_locked(Entry entry) {
  if (entry.name.empty()) throw SwitchError("controller registry: a controller needs a name");
  if (find_locked(entry.name) != nullptr)
    throw SwitchError("controller registry: '" + entry.name + "' is already loaded");
  entries_.push_back(std::move(entry));
}

void ControllerManager::add(const std::string& name, Controller& controller) {
  const std::lock_guard lock(mutex_);
  add_locked({name, &controller, nullptr});
}

std::string ControllerManager::add(LoadedController controller) {
  auto owned = std::make_unique<LoadedController>(std::move(controller));
  Entry entry{owned->info().name, &owned->controller(), std::move(owned)};
  const std::lock_guard lock(mutex_);
  const std::string name = entry.name;
  add_locked(std::move(entry));
  return name;
}

void ControllerManager::set_loader(Loader loader) {
  const std::lock_guard lock(mutex_);
  loader_ = std::move(loader);
}

std::string ControllerManager::load(const std::string& path) { return load_if(path, [] { return true; }); }

std::string ControllerManager::load_if(const std::string& path, const std::function<bool()>& commit) {
  Loader loader;
  {
    const std::lock_guard lock(mutex_);
    loader = loader_;
  }
  if (!loader) throw SwitchError("load " + path + ": this run takes no plugins while it runs");
  // Outside the lock: a status request need not wait for dlopen and configure.
  LoadedController loaded = loader(path);
  return commit() ? add(std::move(loaded)) : std::string();
}

const ControllerManager::Entry* ControllerManager::find_locked(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

Controller* ControllerManager::find(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  const Entry* e = find_locked(name);
  return e == nullptr ? nullptr : e->controller;
}

std::string ControllerManager::name_of_locked(const Controller* controller) const {
  if (controller == nullptr) return {};
  for (const Entry& e : entries_)
    if (e.controller == controller) return e.name;
  return controller->name();  // attached to the loop without being registered
}

std::string ControllerManager::active_name() const {
  const std::lock_guard lock(mutex_);
  return name_of_locked(loop_.active_controller());
}

void ControllerManager::switch_to(const std::string& name) {
  const std::lock_guard lock(mutex_);
  const Entry* e = find_locked(name);
  if (e == nullptr) {
    std::string known;
    for (const Entry& k : entries_) {
      if (!known.empty()) known += ", ";
      known += k.name;
    }
    throw SwitchError("switch " + name + ": no such controller (loaded: " + known + ")");
  }
  const Status status = loop_.request_switch(e->controller);
  if (!status) throw SwitchError(std::string("switch ") + name + ": " + status.message);
}

bool ControllerManager::wait_switch_done(double timeout_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (loop_.switch_pending()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void ControllerManager::set_fallback(const std::string& name) {
  const std::lock_guard lock(mutex_);
  const Entry* e = find_locked(name);
  if (e == nullptr) throw SwitchError("fallback " + name + ": no such controller");
  const Status status = loop_.set_fallback(e->controller);
  if (!status) throw SwitchError(std::string("fallback ") + name + ": " + status.message);
}

void ControllerManager::request_stop() {
  const std::lock_guard lock(mutex_);
  stop_requested_ = true;
  loop_.request_stop();
}

bool ControllerManager::stop_requested() const {
  const std::lock_guard lock(mutex_);
  return stop_requested_;
}

void ControllerManager::drain_events_locked() {
  SwitchEvent event;
  while (loop_.pop_event(event)) {
    ++events_total_;
    history_.push_back(event);
    if (history_.size() > kEventHistory) history_.pop_front();
  }
}

ControllerManager::Snapshot ControllerManager::snapshot() {
  const std::lock_guard lock(mutex_);
  drain_events_locked();
  Snapshot s;
  s.active = name_of_locked(loop_.active_controller());
  s.fallback = loop_.fallback() == nullptr && loop_.hold_fallback() ? kLoopHoldName : name_of_locked(loop_.fallback());
  for (const Entry& e : entries_) s.loaded.push_back(e.name);
  s.switch_pending = loop_.switch_pending();
  s.loop_published = loop_.load_status(s.loop);
  s.events_total = events_total_;
  s.events.assign(history_.begin(), history_.end());
  return s;
}

}  // namespace purkinje
