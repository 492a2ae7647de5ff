// The memory the paper's network needs, known before it allocates, and the early refusal.
#include "purkinje/cerebellar/memory_need.hpp"
#include "purkinje/types/error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace purkinje::cerebellar {
namespace {

TEST(MemoryNeed, ThePapersNetworkHolds36MillionFloatWeights) {
  const MemoryNeed need = network_memory_need(NetworkShape{}, 8192);
  // Table I: every one of the 60,000 granule cells reaches every one of the 600 Purkinje cells.
  EXPECT_EQ(need.weights_bytes, std::size_t{60000} * 600 * sizeof(float));
  EXPECT_GT(need.total_bytes, need.weights_bytes);
  // The rest is per-cell state: a few MB beside the 137 MiB of weights.
  EXPECT_LT(need.total_bytes - need.weights_bytes, std::size_t{8} << 20);
}

TEST(MemoryNeed, ReadsMemAvailableFromProcMeminfo) {
  const std::string meminfo =
      "MemTotal:       24567890 kB\nMemFree:         1234567 kB\nMemAvailable:    2048000 kB\nBuffers: 1 kB\n";
  EXPECT_EQ(mem_available_bytes(meminfo), std::size_t{2048000} * 1024);
  EXPECT_EQ(mem_available_bytes("MemTotal: 1 kB\n"), 0u);
}

TEST(MemoryNeed, ABoardWithLessFailsNamingBothFigures) {
  const MemoryNeed need = network_memory_need(NetworkShape{}, 8192);
  try {
    check_memory(need, std::size_t{100} << 20);  // a 100 MB board
    FAIL() << "no error for a machine with less memory than the network";
  } catch (const purkinje::ResourceError& e) {
    const std::string what = e.what();
    // 60,000 x 600 x 4 B = 144,000,000 B = 137 MiB of weights.
    EXPECT_NE(what.find("(137 MB of PF-PC weights)"), std::string::npos) << what;
    EXPECT_NE(what.find("100 MB available"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_memory(need, std::size_t{1} << 30));
  EXPECT_NO_THROW(check_memory(need, 0));  // unknown: no /proc
}

}  // namespace
}  // namespace purkinje::cerebellar
