// The progress line of long commands: its text and the time-left estimate.
#include <gtest/gtest.h>

#include "progress.hpp"

using mcdt::cli::duration_text;
using mcdt::cli::progress_text;

TEST(Progress, DurationsReadAsSecondsMinutesHours) {
  EXPECT_EQ(duration_text(12.4), "12 s");
  EXPECT_EQ(duration_text(185), "3 min 05 s");
  EXPECT_EQ(duration_text(3720), "1 h 02 min");
  EXPECT_EQ(duration_text(-1), "?");
}

TEST(Progress, TimeLeftIsExtrapolatedFromTheRateSoFar) {
  // 10 of 40 runs in 30 s: 30 more runs at 3 s each.
  const std::string line = progress_text(10, 40, "runs", 30.0);
  EXPECT_NE(line.find("10/40 runs"), std::string::npos) << line;
  EXPECT_NE(line.find("| 30 s |"), std::string::npos) << line;
  EXPECT_NE(line.find("~1 min 30 s left"), std::string::npos) << line;
  EXPECT_EQ(line.find("left"), line.rfind("left"));
  EXPECT_NE(line.find("[######..................]"), std::string::npos) << "a quarter of 24 cells: " << line;
  EXPECT_EQ(progress_text(0, 40, "runs", 1.0).find("left"), std::string::npos) << "no estimate before any is done";
  EXPECT_EQ(progress_text(40, 40, "runs", 9.0).find("left"), std::string::npos) << "nothing left when done";
}
