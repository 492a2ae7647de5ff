#include <gtest/gtest.h>

#include "purkinje/lockfree/latest_value.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje {
namespace {

TEST(LatestValue, EmptyBoxLeavesOutputAlone) {
  LatestValue<int> box;
  int out = -1;
  EXPECT_FALSE(box.has_value());
  EXPECT_FALSE(box.load(out));
  EXPECT_EQ(out, -1);
}

TEST(LatestValue, LoadReportsFreshOnlyOnce) {
  LatestValue<int> box;
  box.store(5);
  EXPECT_TRUE(box.has_value());
  int out = 0;
  EXPECT_TRUE(box.load(out));
  EXPECT_EQ(out, 5);
  out = 0;
  EXPECT_FALSE(box.load(out));
  EXPECT_EQ(out, 5);  // still the latest value
}

TEST(LatestValue, OlderValuesAreOverwritten) {
  LatestValue<int> box;
  for (int i = 1; i <= 10; ++i) box.store(i);
  int out = 0;
  EXPECT_TRUE(box.load(out));
  EXPECT_EQ(out, 10);
  box.store(11);
  box.store(12);
  EXPECT_TRUE(box.load(out));
  EXPECT_EQ(out, 12);
  EXPECT_FALSE(box.load(out));
  EXPECT_EQ(out, 12);
}

TEST(LatestValue, CarriesWholeStructs) {
  LatestValue<JointState> box;
  JointState s;
  s.dof = 3;
  s.position_rad = {0.1, 0.2, 0.3};
  box.store(s);
  JointState out;
  ASSERT_TRUE(box.load(out));
  EXPECT_EQ(out.dof, 3u);
  EXPECT_EQ(out.position_rad, s.position_rad);
}

}  // namespace
}  // namespace purkinje
