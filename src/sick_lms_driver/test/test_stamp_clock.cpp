/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * StampClock: steady-clock ages converted to the stamp clock, fixed and measured rate,
 * on clocks that run at 1x and 3x, step in /clock quanta, stall, and jump.
 */
#include "sick_lms_driver/stamp_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using sick_lms_driver::StampClock;
using Result = StampClock::Result;

namespace
{
constexpr double kAge = 0.19;  // a 732-byte telegram at 38400 Bd [steady s]

/// A simulator clock as seen through /clock: @p rate stamp s per steady s from 1000 s,
/// published every @p period steady s (0: continuous).
struct SimClock
{
  double rate = 1.0;
  double period = 0.0;
  double origin = 1000.0;

  /// The simulator's own (continuous) time at steady time @p t.
  double truth(double t) const { return origin + rate * t; }
  /// The newest /clock a subscriber holds at steady time @p t.
  double now(double t) const { return period > 0.0 ? truth(std::floor(t / period) * period) : truth(t); }
};

/// Feeds one reading per @p dt steady s over [t0, t1) and checks every outcome with @p check.
void run(StampClock* c, const std::function<double(double)>& stamp_now, double t0, double t1, double dt,
         const std::function<void(double t, double now, Result r, double back)>& check)
{
  // Indexed, so that the readings' times carry no accumulated rounding.
  for (int i = 0; t0 + i * dt < t1; ++i)
  {
    const double t = t0 + i * dt;
    const double now = stamp_now(t);
    double back = -1.0;
    const Result r = c->stamp(t, now, kAge, 0.0, &back);
    check(t, now, r, back);
  }
}

TEST(StampClock, FixedRateIsExactlyTheSteadyAge)
{
  StampClock c(false);
  double rate = 0.0;
  ASSERT_TRUE(c.rate(&rate));
  EXPECT_EQ(rate, 1.0);
  double back = -1.0;
  ASSERT_EQ(c.stamp(5.0, 1.7e9, kAge, 0.0, &back), Result::kStamped);
  EXPECT_EQ(back, kAge);
  ASSERT_EQ(c.stamp(5.1, 1.7e9, kAge, 0.2, &back), Result::kStamped);
  EXPECT_EQ(back, kAge + 0.2);
  // A negative offset larger than the age would stamp after now: clamped to now.
  ASSERT_EQ(c.stamp(5.2, 1.7e9, 0.1, -0.5, &back), Result::kStamped);
  EXPECT_EQ(back, 0.0);
  EXPECT_EQ(c.stamp(5.3, 0.0, kAge, 0.0, &back), Result::kNoClock);
  // Too young a clock to hold the stamp: no zero or negative stamp.
  EXPECT_EQ(c.stamp(5.4, 0.1, kAge, 0.0, &back), Result::kNoClock);
  EXPECT_EQ(c.stamp(5.5, kAge, kAge, 0.0, &back), Result::kNoClock);
}

TEST(StampClock, MeasuredRateIsOneOnASteadyEqualClock)
{
  StampClock c(true);
  SimClock sim;
  int stamped = 0;
  run(
      &c, [&](double t) { return sim.now(t); }, 0.0, 3.0, 0.1,
      [&](double t, double now, Result r, double back)
      {
        if (t < StampClock::kMinBaseline - 1e-9)
        {
          EXPECT_EQ(r, Result::kNoRate) << "t " << t;
          return;
        }
        ASSERT_EQ(r, Result::kStamped) << "t " << t;
        EXPECT_NEAR(back, kAge, 1e-9);
        EXPECT_LE(now - back, now);
        ++stamped;
      });
  double rate = 0.0;
  ASSERT_TRUE(c.rate(&rate));
  EXPECT_NEAR(rate, 1.0, 1e-9);
  EXPECT_EQ(stamped, 25);
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, MeasuredRateIsThreeOnAClockRunningThreeTimesFaster)
{
  StampClock c(true);
  SimClock sim;
  sim.rate = 3.0;
  int stamped = 0;
  run(
      &c, [&](double t) { return sim.now(t); }, 0.0, 3.0, 0.0968,
      [&](double t, double, Result r, double back)
      {
        if (r == Result::kNoRate)
        {
          EXPECT_LT(t, StampClock::kMinBaseline + 0.0968) << "no rate at t " << t;
          return;
        }
        ASSERT_EQ(r, Result::kStamped);
        // The stamp is where the event happened on the stamp clock.
        EXPECT_NEAR(back, 3.0 * kAge, 1e-9);
        ++stamped;
      });
  EXPECT_GE(stamped, 25);
  double rate = 0.0;
  ASSERT_TRUE(c.rate(&rate));
  EXPECT_NEAR(rate, 3.0, 1e-9);
}

TEST(StampClock, QuantisedClockStaysWithinOneStep)
{
  // A simulator publishing /clock every 5 ms wall at 3x: steps of 15 ms of sim time,
  // read at scan times that do not line up with them.
  StampClock c(true);
  SimClock sim;
  sim.rate = 3.0;
  sim.period = 0.005;
  const double step = sim.rate * sim.period;
  int stamped = 0;
  run(
      &c, [&](double t) { return sim.now(t); }, 0.0013, 6.0, 0.0971,
      [&](double t, double now, Result r, double back)
      {
        if (r == Result::kNoRate)
          return;
        ASSERT_EQ(r, Result::kStamped);
        ++stamped;
        EXPECT_GE(back, 0.0);
        double rate = 0.0;
        ASSERT_TRUE(c.rate(&rate));
        // Two readings each up to one step old, >= 0.5 s apart.
        const double rate_error = step / StampClock::kMinBaseline;
        EXPECT_NEAR(rate, 3.0, rate_error + 1e-9);
        // The stamp lies within one step (plus the rate error over the age) of the true time.
        const double truth = sim.truth(t - kAge);
        EXPECT_NEAR(now - back, truth, step + rate_error * kAge + 1e-9) << "t " << t;
      });
  EXPECT_GE(stamped, 50);
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, StalledClockStampsAtNowAndRecovers)
{
  // Running at 3x, paused for 2 s, running again: a stalled clock is no jump.
  StampClock c(true);
  auto clock = [](double t)
  {
    if (t < 2.0)
      return 1000.0 + 3.0 * t;
    if (t < 4.0)
      return 1006.0;
    return 1006.0 + 3.0 * (t - 4.0);
  };
  run(&c, clock, 0.0, 7.0, 0.1,
      [&](double t, double now, Result r, double back)
      {
        if (t < StampClock::kMinBaseline - 1e-9)
          return;
        ASSERT_EQ(r, Result::kStamped) << "t " << t;
        EXPECT_GE(back, 0.0);
        EXPECT_LE(back, 3.0 * kAge + 1e-9);
        if (t > 2.5 + 1e-9 && t < 4.0)
          EXPECT_NEAR(back, 0.0, 1e-9) << "t " << t << ": the clock has not moved for 0.5 s";
        if (t > 4.5 + 1e-9)
          EXPECT_NEAR(back, 3.0 * kAge, 1e-9) << "t " << t;
        EXPECT_GT(now - back, 0.0);
      });
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, BackwardStepRestartsTheRate)
{
  // A simulation reset: the clock goes from 1006 s back to 1 s and runs on at 3x.
  StampClock c(true);
  auto clock = [](double t) { return t < 2.0 ? 1000.0 + 3.0 * t : 1.0 + 3.0 * (t - 2.0); };
  double last_stamp_before = 0.0;
  run(&c, clock, 0.0, 5.0, 0.1,
      [&](double t, double now, Result r, double back)
      {
        if (t < 2.0 - 1e-9)
        {
          if (r == Result::kStamped)
            last_stamp_before = now - back;
          return;
        }
        // Neither the old history (a negative rate: a stamp in the future) nor a guess.
        if (t < 2.0 + StampClock::kMinBaseline - 1e-9)
        {
          EXPECT_EQ(r, Result::kNoRate) << "t " << t;
          return;
        }
        ASSERT_EQ(r, Result::kStamped) << "t " << t;
        EXPECT_NEAR(back, 3.0 * kAge, 1e-9) << "t " << t;
        EXPECT_LE(now - back, now);
        EXPECT_GT(now - back, 0.0);
      });
  EXPECT_GT(last_stamp_before, 1000.0);
  EXPECT_EQ(c.jumps(), 1u);
}

TEST(StampClock, BackwardStepNearZeroNeverStampsAtOrBeforeZero)
{
  StampClock c(true);
  auto clock = [](double t) { return t < 2.0 ? 1000.0 + 3.0 * t : 0.01 + 0.1 * (t - 2.0); };
  int no_clock = 0;
  run(&c, clock, 0.0, 6.0, 0.1,
      [&](double t, double now, Result r, double back)
      {
        if (r == Result::kStamped)
        {
          EXPECT_GT(now - back, 0.0) << "t " << t;
          EXPECT_LE(now - back, now) << "t " << t;
        }
        if (r == Result::kNoClock)
          ++no_clock;
      });
  // Once the rate is known (0.5 s after the reset) the clock reads 0.06 s and holds the
  // 0.019 s age: never a stamp at or before zero, and no scan refused for want of a clock.
  EXPECT_EQ(no_clock, 0);
  double rate = 0.0;
  ASSERT_TRUE(c.rate(&rate));
  EXPECT_NEAR(rate, 0.1, 1e-9);
  EXPECT_EQ(c.jumps(), 1u);
  double back = 0.0;
  // A large device offset on a clock that has barely started: not stamped.
  EXPECT_EQ(c.stamp(6.1, clock(6.1), kAge, 0.9, &back), Result::kNoClock);
}

TEST(StampClock, ForwardJumpRestartsTheRate)
{
  StampClock c(true);
  auto clock = [](double t) { return t < 2.0 ? 1000.0 + 3.0 * t : 1600.0 + 3.0 * t; };
  run(&c, clock, 0.0, 4.0, 0.1,
      [&](double t, double, Result r, double back)
      {
        if (t > 2.0 - 1e-9 && t < 2.0 + StampClock::kMinBaseline - 1e-9)
          EXPECT_EQ(r, Result::kNoRate) << "t " << t;
        if (r == Result::kStamped)
          EXPECT_NEAR(back, 3.0 * kAge, 1e-9) << "t " << t << ": the jump leaked into the rate";
      });
  EXPECT_EQ(c.jumps(), 1u);
}

TEST(StampClock, NoClockUntilTheFirstClockMessage)
{
  // Sim time before /clock reads 0; its start is no jump and no sample before it counts.
  StampClock c(true);
  auto clock = [](double t) { return t < 1.0 ? 0.0 : 500.0 + 3.0 * (t - 1.0); };
  run(&c, clock, 0.0, 3.0, 0.1,
      [&](double t, double, Result r, double back)
      {
        if (t < 1.0 - 1e-9)
          EXPECT_EQ(r, Result::kNoClock) << "t " << t;
        else if (t < 1.0 + StampClock::kMinBaseline - 1e-9)
          EXPECT_EQ(r, Result::kNoRate) << "t " << t;
        else
        {
          ASSERT_EQ(r, Result::kStamped) << "t " << t;
          EXPECT_NEAR(back, 3.0 * kAge, 1e-9);
        }
      });
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, FrequentReadingsStillSpanTheBaseline)
{
  // Readings every millisecond (far more than the ring holds over 0.5 s).
  StampClock c(true);
  double rate = 0.0;
  for (int i = 0; i < 2000; ++i)
  {
    const double t = i * 0.001;
    c.observe(t, 1000.0 + 2.0 * t);
    if (t > StampClock::kMinBaseline + StampClock::kSampleSpacing + 1e-9)
    {
      ASSERT_TRUE(c.rate(&rate)) << "t " << t;
      EXPECT_NEAR(rate, 2.0, 1e-9);
    }
  }
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, SlowReadingsGetARateFromTheSecond)
{
  // 9600 Bd at 0.25 deg: one scan per 1.6 s.
  StampClock c(true);
  double back = 0.0;
  EXPECT_EQ(c.stamp(0.0, 1000.0, 1.5, 0.0, &back), Result::kNoRate);
  ASSERT_EQ(c.stamp(1.6, 1004.8, 1.5, 0.0, &back), Result::kStamped);
  EXPECT_NEAR(back, 4.5, 1e-9);
}

TEST(StampClock, FollowsARateChange)
{
  StampClock c(true);
  auto clock = [](double t) { return t < 2.0 ? 1000.0 + 3.0 * t : 1006.0 + (t - 2.0); };
  double rate = 0.0;
  for (double t = 0.0; t < 4.0; t += 0.1)
  {
    c.observe(t, clock(t));
    if (t > 2.0 + StampClock::kMinBaseline + 0.1)
    {
      ASSERT_TRUE(c.rate(&rate));
      EXPECT_NEAR(rate, 1.0, 1e-9) << "t " << t;
    }
  }
  EXPECT_EQ(c.jumps(), 0u);
}

TEST(StampClock, FastestRateIsClamped)
{
  // Steps of up to kMaxRate * dt + kJumpSlack are no jump but the rate stays within kMaxRate.
  StampClock c(true);
  double s = 1000.0;
  for (double t = 0.0; t < 1.0; t += 0.1)
  {
    c.observe(t, s);
    s += StampClock::kMaxRate * 0.1 + 0.4;
  }
  double rate = 0.0;
  ASSERT_TRUE(c.rate(&rate));
  EXPECT_EQ(rate, StampClock::kMaxRate);
  EXPECT_EQ(c.jumps(), 0u);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
