// The paper-size controller allocates nothing in activate, update or deactivate.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "controller_fixture.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/step_worker.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

// Full size, 500 steps (1 s), counting the GC spikes; `all_threads` counts the worker's allocations too.
void run_guarded(const ControllerConfig& c, CerebellarController& ctl, bool all_threads, std::uint64_t& pf_spikes) {
  ASSERT_EQ(ctl.network()->shape().gc_count(), 60000u);
  ASSERT_EQ(ctl.network()->weights().size(), 36000000u);
  JointState state;
  state.dof = 7;
  JointReference ref;
  ref.dof = 7;
  JointCommand cmd;
  pf_spikes = 0;
  {
    purkinje::test::AllocationGuard guard;
    ASSERT_TRUE(ctl.activate(state, cmd).is_ok());
    for (int n = 0; n < 500; ++n) {
      const double t = n * 0.002;
      for (std::size_t j = 0; j < 7; ++j) {
        const double mid = 0.5 * (c.envelope.position_min_rad[j] + c.envelope.position_max_rad[j]);
        const double amp = 0.5 * (c.envelope.position_max_rad[j] - c.envelope.position_min_rad[j]);
        ref.position_rad[j] = mid + amp * std::sin(3.14159265358979 * t);
        state.position_rad[j] = mid;
      }
      UpdateInput in{t, 0.002, &state, &ref};
      ASSERT_TRUE(ctl.update(in, cmd).is_ok());
      pf_spikes += ctl.network()->last_step_spikes().gc;
    }
    ctl.deactivate();
    EXPECT_EQ(guard.allocations(), 0u);
    if (all_threads) {
      EXPECT_EQ(guard.allocations_all_threads(), 0u);
    }
  }
}

TEST(CerebellarControllerRealtime, FullSizeUpdatesAllocateNothing) {
  const ControllerConfig c = cerebellar::test::baxter_config();
  CerebellarController ctl;
  ctl.configure(c);
  ASSERT_FALSE(ctl.pipelined());
  std::uint64_t pf_spikes = 0;
  run_guarded(c, ctl, false, pf_spikes);
  std::printf("full size: %.2f GC spikes per step, %llu DCN spikes, LTD history overflows %llu\n",
              static_cast<double>(pf_spikes) / 500.0,
              static_cast<unsigned long long>(ctl.network()->total_spikes().dcn),
              static_cast<unsigned long long>(ctl.network()->ltd_history_overflows()));
  EXPECT_GT(pf_spikes, 0u);
  EXPECT_EQ(ctl.network()->ltd_history_overflows(), 0u);
}

// Pipelined, the step runs on the worker thread: neither thread may allocate.
TEST(CerebellarControllerRealtime, FullSizePipelinedUpdatesAllocateNothingOnEitherThread) {
  if (usable_cpus() < 2) GTEST_SKIP() << "one CPU: nothing to pipeline onto";
  ControllerConfig c = cerebellar::test::baxter_config();
  c.params.set_text("pipeline", "always");
  CerebellarController ctl;
  ctl.configure(c);
  ASSERT_TRUE(ctl.pipelined());
  std::uint64_t pf_spikes = 0;
  run_guarded(c, ctl, true, pf_spikes);
  EXPECT_GT(pf_spikes, 0u);
}

}  // namespace
