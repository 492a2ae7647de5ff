// Shared by the DDS tests: Baxter's left arm as the configured joints, and polling with
// a bound that only decides failure (no test measures how long anything takes).
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

#include "purkinje/hal/dds_config.hpp"
#include "purkinje/hal/dds_messages.hpp"

namespace purkinje::test {

// Each test gets its own domain, so tests run in parallel without cross-talk.
inline hal::DdsConfig baxter_left_arm(std::uint32_t domain_id) {
  hal::DdsConfig config;
  config.domain_id = domain_id;
  config.joint_names = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};
  // baxter_description URDF effort limits, N m.
  config.effort_limit_nm = {50.0, 50.0, 50.0, 50.0, 15.0, 15.0, 15.0};
  // Deep enough that no malformed test sample is overwritten before the reader takes it.
  config.qos.history_depth = 16;
  return config;
}

// A well-formed message for `config`'s joints in its order; joint j carries
// position j + 0.125, velocity -j, effort 2j (exact in binary).
inline hal::JointStateMessage joint_state_message(const hal::DdsConfig& config, std::int32_t sec) {
  hal::JointStateMessage message;
  message.stamp_sec = sec;
  message.name = config.joint_names;
  for (std::size_t j = 0; j < config.joint_names.size(); ++j) {
    message.position.push_back(static_cast<double>(j) + 0.125);
    message.velocity.push_back(-static_cast<double>(j));
    message.effort.push_back(2.0 * static_cast<double>(j));
  }
  return message;
}

template <class Predicate>
bool eventually(Predicate predicate, double bound_s = 5.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound_s);
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace purkinje::test
