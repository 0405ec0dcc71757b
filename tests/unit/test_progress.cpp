// The progress part of the live lines (process/progress.hpp).
#include <gtest/gtest.h>

#include <chrono>

#include "process/progress.hpp"

namespace swarm {
namespace {

TEST(ProgressText, TotalSpeedAndWallTimeLeft) {
  // 30 of 120 simulated s, 30 simulated s in 10 wall s: 3x, and the 90 s
  // still to fly take 30 wall s at that speed.
  EXPECT_EQ(progress_text(30.0, 120.0, 30.0, 10.0), "t=  30.00 / 120.00 s (25%)  3.00x real time  30.0 s wall left");
  // Lockstep, faster than 10x: one decimal; minutes once past 60 s.
  EXPECT_EQ(progress_text(10.0, 1210.0, 10.0, 0.5), "t=  10.00 / 1210.00 s (0%)  20.0x real time  1 min 00 s wall left");
}

TEST(ProgressText, NoTotalNoTimeLeft) {
  EXPECT_EQ(progress_text(5.0, 0.0, 5.0, 5.0), "t=   5.00 s  1.00x real time") << "--duration 0: until stopped";
}

TEST(ProgressText, FirstLineHasNoSpeed) {
  EXPECT_EQ(progress_text(0.0, 60.0, 0.0, 0.0), "t=   0.00 / 60.00 s (0%)");
}

TEST(ProgressText, PastTheTotalIsDone) {
  EXPECT_EQ(progress_text(61.0, 60.0, 61.0, 1.0), "t=  61.00 / 60.00 s (100%)  61.0x real time  0.0 s wall left");
}

TEST(WallDurationText, SecondsMinutesHours) {
  EXPECT_EQ(wall_duration_text(2.56), "2.6 s");
  EXPECT_EQ(wall_duration_text(245.0), "4 min 05 s");
  EXPECT_EQ(wall_duration_text(3720.0), "1 h 02 min");
  EXPECT_EQ(wall_duration_text(-1.0), "?");
}

TEST(ProgressMeter, SpeedCountsFromTheFirstLine) {
  using std::chrono::seconds;
  ProgressMeter meter(100.0);
  const ProgressMeter::Clock::time_point start{};
  EXPECT_EQ(meter.line(20.0, start), "t=  20.00 / 100.00 s (20%)") << "the first line starts the clock";
  // 20 -> 40 simulated s in 4 wall s: 5x; 60 s left take 12 s.
  EXPECT_EQ(meter.line(40.0, start + seconds(4)), "t=  40.00 / 100.00 s (40%)  5.00x real time  12.0 s wall left");
}

}  // namespace
}  // namespace swarm
