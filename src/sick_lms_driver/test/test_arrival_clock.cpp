/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * ArrivalClock on an injected timeline: byte times within a chunk, the previous read
 * as a floor, extrapolation past the oldest mark, the ring of marks, no allocation.
 */
#include "sick_lms_driver/arrival_clock.h"

#include <gtest/gtest.h>

#include "test_util.h"

using sick_lms_driver::ArrivalClock;

namespace
{
using Clock = ArrivalClock::Clock;

Clock::time_point at(double s)
{
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)));
}

double seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

TEST(ArrivalClock, BytesOfAChunkAreOneByteTimeApartUpToTheRead)
{
  ArrivalClock c(0.001);
  c.addChunk(5, at(10.0));  // bytes 0..4, previous read long ago
  EXPECT_EQ(c.addChunk(10, at(20.0)), 5u);
  EXPECT_EQ(c.received(), 15u);
  EXPECT_NEAR(seconds(c.arrivalOf(14)), 20.0, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(5)), 20.0 - 0.009, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(4)), 10.0, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(0)), 10.0 - 0.004, 1e-9);
}

TEST(ArrivalClock, NoByteArrivedBeforeThePreviousReadReturned)
{
  ArrivalClock c(0.001);
  c.addChunk(1, at(1.0));
  c.addChunk(1000, at(1.1));  // 1000 byte times = 1 s, but the last read was 0.1 s ago
  EXPECT_NEAR(seconds(c.arrivalOf(1)), 1.0, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(1000)), 1.1, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(951)), 1.1 - 0.049, 1e-9);
}

TEST(ArrivalClock, FirstByteOfATelegramFromItsLastByte)
{
  ArrivalClock c(10.0 / 500000.0);
  c.addChunk(372, at(5.0));
  // A 372-byte telegram ending at the chunk's last byte began 371 byte times earlier.
  EXPECT_NEAR(seconds(c.firstByteOf(371, 372)), 5.0 - 371 * 2e-5, 1e-9);
  // One that would begin before the stream starts is placed at offset 0.
  EXPECT_NEAR(seconds(c.firstByteOf(10, 372)), seconds(c.arrivalOf(0)), 1e-12);
}

TEST(ArrivalClock, ByteTimeFollowsTheLineRate)
{
  ArrivalClock c(0.001);
  c.addChunk(11, at(3.0));
  c.setByteSeconds(0.002);
  EXPECT_DOUBLE_EQ(c.byteSeconds(), 0.002);
  EXPECT_NEAR(seconds(c.arrivalOf(0)), 3.0 - 0.020, 1e-9);
}

TEST(ArrivalClock, OlderThanEveryMarkIsExtrapolatedFromTheOldest)
{
  ArrivalClock c(0.001);
  for (std::size_t i = 0; i < ArrivalClock::kMarks + 1; ++i)
    c.addChunk(1, at(100.0 + i));
  // Byte 0's mark was overwritten; byte 1 is the oldest one remembered (read at 101 s).
  EXPECT_NEAR(seconds(c.arrivalOf(1)), 101.0, 1e-9);
  EXPECT_NEAR(seconds(c.arrivalOf(0)), 101.0 - 0.001, 1e-9);
}

TEST(ArrivalClock, MarkingAndLookUpsAllocateNothing)
{
  ArrivalClock c(0.001);
  const uint64_t before = sick_lms_driver::test::allocationCount();
  double sum = 0.0;
  for (int i = 0; i < 5000; ++i)
  {
    c.addChunk(37, at(1.0 + 0.01 * i));
    sum += seconds(c.firstByteOf(c.received() - 1, 372));
  }
  EXPECT_EQ(sick_lms_driver::test::allocationCount() - before, 0u);
  EXPECT_GT(sum, 0.0);
  // The counter does see allocations.
  static int* volatile sink = nullptr;
  sink = new int(1);
  EXPECT_GE(sick_lms_driver::test::allocationCount() - before, 1u);
  delete sink;
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// A line paced on a clock three times the steady one (an emulator on simulated time at
// time scale 3): each byte is a third of its byte time back in steady time.
TEST(ArrivalClock, LineRateShortensTheByteTimeInSteadyTime)
{
  ArrivalClock c(0.003);
  c.addChunk(1, at(1.0));
  c.addChunk(10, at(2.0));  // bytes 1..10
  EXPECT_NEAR(seconds(c.arrivalOf(1)), 2.0 - 9 * 0.003, 1e-9);
  c.setLineRate(3.0);
  EXPECT_DOUBLE_EQ(c.lineRate(), 3.0);
  EXPECT_NEAR(seconds(c.arrivalOf(1)), 2.0 - 9 * 0.001, 1e-9);
  c.setLineRate(0.0);  // not a rate: a real line
  EXPECT_DOUBLE_EQ(c.lineRate(), 1.0);
  EXPECT_NEAR(seconds(c.arrivalOf(1)), 2.0 - 9 * 0.003, 1e-9);
}
