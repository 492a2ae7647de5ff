// Two processes on loopback UDP: a robot endpoint here, DdsHardware in a forked child
// answering each state with a command. Its own executable: the fork needs a process with
// no DDS entity created before it.
#include <gtest/gtest.h>

#include "dds_fixture.hpp"
#include "purkinje/hal/dds_round_trip.hpp"

namespace purkinje::test {
namespace {

TEST(DdsRoundTrip, EveryStateIsAnsweredAcrossProcesses) {
  hal::RoundTripOptions options;
  options.samples = 200;
  options.period_s = 0.002;
  options.timeout_s = 1.0;  // generous: a loss here is a broken path, not a slow machine
  options.separate_process = true;
  const hal::RoundTripResult result = hal::measure_round_trip(baxter_left_arm(170), options);
  EXPECT_EQ(result.lost, 0u);
  EXPECT_EQ(result.samples, 200u);
  EXPECT_GT(result.p50_us, 0.0);
  EXPECT_LE(result.p50_us, result.p99_us);
  EXPECT_LE(result.p99_us, result.max_us);
}

}  // namespace
}  // namespace purkinje::test
