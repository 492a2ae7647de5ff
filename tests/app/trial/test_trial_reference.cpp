#include "trial/trial_reference.hpp"

#include <gtest/gtest.h>

#include "trial/trial_order.hpp"

namespace purkinje::app {
namespace {

// Three segments of four samples; sample value = 10 * segment + index, so every read says
// which segment and sample it came from.
Trajectory numbered_trajectory() {
  Trajectory t;
  t.samples_per_segment = 4;
  t.samples.resize(12);
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    t.samples[i].dof = kArmDof;
    t.samples[i].position_rad[0] = static_cast<double>(10 * (i / 4) + i % 4);
  }
  return t;
}

TEST(TrialReference, ServesEachTrialsSegmentFromItsFirstTick) {
  const Trajectory t = numbered_trajectory();
  TrialReference ref(t, {2, 0, 1});
  JointReference out;
  ref.begin_trial(0, 0);
  for (std::uint64_t tick = 0; tick < 4; ++tick) {
    ref.sample(tick, out);
    EXPECT_EQ(out.position_rad[0], 20.0 + static_cast<double>(tick));
  }
  ref.begin_trial(1, 4);
  ref.sample(4, out);
  EXPECT_EQ(out.position_rad[0], 0.0);
  ref.sample(7, out);
  EXPECT_EQ(out.position_rad[0], 3.0);
  ref.sample(9, out);  // past the trial's end: holds its last sample
  EXPECT_EQ(out.position_rad[0], 3.0);
  ref.begin_trial(2, 8);
  ref.sample(9, out);
  EXPECT_EQ(out.position_rad[0], 11.0);
}

}  // namespace
}  // namespace purkinje::app

#include "alloc_guard.hpp"
#include "trial/trial_metrics.hpp"

namespace purkinje::app {
namespace {

// What the loop calls every tick from the app: the reference and the metrics.
TEST(RtPath, ReferenceAndMetricsDoNotAllocate) {
  const Trajectory t = numbered_trajectory();
  TrialReference ref(t, trial_segments(TrialOrder::kRandomSegment, 3, 10, 1234));
  TrialMetrics metrics(kMaeJoints, 25, 4);
  JointReference out;
  ref.begin_trial(0, 0);
  metrics.begin_trial();
  test::AllocationGuard guard;
  for (std::uint64_t tick = 0; tick < 40; ++tick) {  // 10 trials' worth, past the buffer size
    ref.sample(tick, out);
    metrics.add(out.position_rad, JointVector{}, JointVector{}, 1.0);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace purkinje::app
