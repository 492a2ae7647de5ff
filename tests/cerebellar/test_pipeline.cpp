// `pipeline`: the network's step on a second core gives the torques of one thread, bit for bit.
#include <gtest/gtest.h>
#include <sched.h>

#include <stdexcept>
#include <string>

#include "controller_fixture.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/step_worker.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

ControllerConfig with_pipeline(const char* mode) {
  ControllerConfig c = cerebellar::test::small_config();
  c.params.set_text("pipeline", mode);
  return c;
}

TEST(Pipeline, GivesTheTorquesOfOneThreadBitForBit) {
  if (usable_cpus() < 2) GTEST_SKIP() << "one CPU: nothing to pipeline onto";
  const ControllerConfig one_cfg = with_pipeline("never"), two_cfg = with_pipeline("always");
  CerebellarController one, two;
  one.configure(one_cfg);
  two.configure(two_cfg);
  ASSERT_FALSE(one.pipelined());
  ASSERT_TRUE(two.pipelined());
  JointState state;
  state.dof = 7;
  JointReference desired;
  desired.dof = 7;
  JointCommand a, b;
  ASSERT_TRUE(one.activate(state, a).is_ok());
  ASSERT_TRUE(two.activate(state, b).is_ok());
  // 3000 steps (6 s, 3 sweeps), deactivated and activated again half way as a swap does:
  // the torques in flight and the step running beside the arm must survive it.
  for (int n = 0; n < 3000; ++n) {
    cerebellar::test::sweep_envelope(one_cfg, n, desired, state);
    if (n == 1500) {
      one.deactivate();
      two.deactivate();
      ASSERT_TRUE(one.activate(state, a).is_ok());
      ASSERT_TRUE(two.activate(state, b).is_ok());
    }
    UpdateInput in{0.002 * n, 0.002, &state, &desired};
    ASSERT_TRUE(one.update(in, a).is_ok());
    ASSERT_TRUE(two.update(in, b).is_ok());
    for (std::size_t j = 0; j < 7; ++j) ASSERT_EQ(a.torque_nm[j], b.torque_nm[j]) << "step " << n << " joint " << j;
  }
  one.deactivate();
  two.deactivate();
  // Learning took the same course: every PF-PC weight is where one thread put it.
  const auto& wa = one.network()->weights();
  const auto& wb = two.network()->weights();
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t i = 0; i < wa.size(); ++i) ASSERT_EQ(wa[i], wb[i]) << "weight " << i;
  EXPECT_GT(one.network()->total_spikes().dcn, 0u);
  EXPECT_GT(one.network()->total_spikes().cf, 0u);
  EXPECT_EQ(one.network()->total_spikes().dcn, two.network()->total_spikes().dcn);
}

// Restricts the calling thread to one CPU for its lifetime (what auto reads), then restores it.
class OneCpu {
 public:
  OneCpu() {
    sched_getaffinity(0, sizeof(saved_), &saved_);
    cpu_set_t one;
    CPU_ZERO(&one);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
      if (CPU_ISSET(cpu, &saved_)) {
        CPU_SET(cpu, &one);
        break;
      }
    sched_setaffinity(0, sizeof(one), &one);
  }
  ~OneCpu() { sched_setaffinity(0, sizeof(saved_), &saved_); }

 private:
  cpu_set_t saved_;
};

TEST(Pipeline, AutoUsesASecondCpuOnlyWhenThereIsOne) {
  CerebellarController ctl;
  {
    OneCpu pinned;
    ASSERT_EQ(usable_cpus(), 1u);
    ctl.configure(with_pipeline("auto"));
    EXPECT_FALSE(ctl.pipelined());
    // `always` says so instead of running two threads on one core.
    CerebellarController strict;
    try {
      strict.configure(with_pipeline("always"));
      FAIL() << "pipeline: always configured on one CPU";
    } catch (const purkinje::ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("pipeline: always needs 2 CPUs"), std::string::npos) << e.what();
    }
  }
  if (usable_cpus() < 2) GTEST_SKIP() << "one CPU";
  ctl.configure(with_pipeline("auto"));
  EXPECT_TRUE(ctl.pipelined());
}

TEST(Pipeline, AutoStaysOnOneThreadWithoutAnEfferentDelay) {
  ControllerConfig c = with_pipeline("auto");
  c.params.set_numbers("efferent_delay_s", {0.0});
  CerebellarController ctl;
  ctl.configure(c);
  EXPECT_FALSE(ctl.pipelined());
}

TEST(Pipeline, AlwaysWithoutAnEfferentDelayIsAParameterError) {
  ControllerConfig c = with_pipeline("always");
  c.params.set_numbers("efferent_delay_s", {0.0});
  CerebellarController ctl;
  try {
    ctl.configure(c);
    FAIL() << "configure accepted pipeline: always with no efferent delay";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline: always needs an efferent_delay_s of at least one control period"),
              std::string::npos)
        << e.what();
  }
}

TEST(Pipeline, UnknownModeIsAParameterErrorNamingTheChoices) {
  CerebellarController ctl;
  try {
    ctl.configure(with_pipeline("sometimes"));
    FAIL() << "configure accepted pipeline: sometimes";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline: expected auto, always or never, got 'sometimes'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
