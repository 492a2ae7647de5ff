#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "purkinje/rt_setup.hpp"

namespace purkinje {
namespace {

bool any_warning_contains(const RtReport& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(RtSetup, DisabledDoesNothing) {
  const RtReport r = apply_rt_options(RtOptions{});
  EXPECT_FALSE(r.fifo_granted);
  EXPECT_FALSE(r.memory_locked);
  EXPECT_FALSE(r.affinity_set);
  EXPECT_TRUE(r.warnings.empty());
}

// On a throwaway thread, so the test process keeps its normal scheduling.
RtReport apply_on_thread(const RtOptions& options) {
  RtReport report;
  std::thread([&] { report = apply_rt_options(options); }).join();
  return report;
}

TEST(RtSetup, PriorityOutOfRangeIsAWarning) {
  RtOptions o;
  o.enabled = true;
  o.priority = 1000;
  o.lock_memory = false;
  const RtReport r = apply_on_thread(o);
  EXPECT_FALSE(r.fifo_granted);
  EXPECT_TRUE(any_warning_contains(r, "SCHED_FIFO priority 1000 is outside")) << r.warnings.size();
}

TEST(RtSetup, FifoIsGrantedOrExplained) {
  RtOptions o;
  o.enabled = true;
  o.priority = 10;
  o.lock_memory = false;
  o.cpu = 0;
  const RtReport r = apply_on_thread(o);
  if (r.fifo_granted) {
    EXPECT_EQ(r.priority, 10);
  } else {
    EXPECT_TRUE(any_warning_contains(r, "SCHED_FIFO priority 10 refused"));
  }
  EXPECT_TRUE(r.affinity_set || any_warning_contains(r, "CPU 0"));
}

TEST(RtSetup, MissingCpuIsAWarning) {
  RtOptions o;
  o.enabled = true;
  o.priority = 1000;
  o.lock_memory = false;
  o.cpu = 100000;
  const RtReport r = apply_on_thread(o);
  EXPECT_FALSE(r.affinity_set);
  EXPECT_TRUE(any_warning_contains(r, "CPU 100000 does not exist"));
}

}  // namespace
}  // namespace purkinje
