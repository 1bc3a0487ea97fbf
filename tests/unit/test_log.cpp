// Tests of the log helpers: durations as the progress lines and the sweep print them.
#include <gtest/gtest.h>

#include <cmath>

#include "gouge/core/log.hpp"

namespace {

TEST(Log, DurationsRoundToTheLastUnitShown) {
  EXPECT_EQ(gouge::format_duration(0.0), "0 s");
  EXPECT_EQ(gouge::format_duration(42.4), "42 s");
  EXPECT_EQ(gouge::format_duration(59.6), "1 min 00 s");
  EXPECT_EQ(gouge::format_duration(185.0), "3 min 05 s");
  // 42 min 59.6 s was printed "42 min 60 s".
  EXPECT_EQ(gouge::format_duration(42 * 60 + 59.6), "43 min 00 s");
  EXPECT_EQ(gouge::format_duration(3599.6), "1 h 00 min");
  EXPECT_EQ(gouge::format_duration(2 * 3600 + 7 * 60 + 10.0), "2 h 07 min");
  EXPECT_EQ(gouge::format_duration(3 * 3600 + 59 * 60 + 40.0), "4 h 00 min");
  EXPECT_EQ(gouge::format_duration(1.5 * 86400), "1.5 d");
  EXPECT_EQ(gouge::format_duration(NAN), "?");
}

}  // namespace
