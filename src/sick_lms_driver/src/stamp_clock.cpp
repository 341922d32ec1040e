/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/stamp_clock.h"

#include <algorithm>

namespace sick_lms_driver
{
StampClock::StampClock(bool measure_rate) : measure_rate_(measure_rate) {}

void StampClock::restartAt(const Sample& s)
{
  samples_[0] = s;
  head_ = 1;
  count_ = 1;
  last_ = s;
  have_last_ = true;
}

void StampClock::observe(double steady_now, double stamp_now)
{
  if (!measure_rate_)
    return;
  if (stamp_now <= 0.0)
  {
    // No clock yet (sim time before /clock): nothing recorded so far can be trusted.
    count_ = 0;
    have_last_ = false;
    return;
  }
  const Sample s{ steady_now, stamp_now };
  if (!have_last_)
  {
    restartAt(s);
    return;
  }
  const double dt = steady_now - last_.steady;
  const double ds = stamp_now - last_.stamp;
  // A clock stepped back (simulation reset) or forward further than any sane rate would
  // make every rate over this step meaningless: start over from this reading.
  if (dt < 0.0 || ds < 0.0 || ds > kMaxRate * dt + kJumpSlack)
  {
    ++jumps_;
    restartAt(s);
    return;
  }
  last_ = s;
  const Sample& newest = samples_[(head_ + kSamples - 1) % kSamples];
  if (count_ == 0 || steady_now - newest.steady >= kSampleSpacing)
  {
    samples_[head_] = s;
    head_ = (head_ + 1) % kSamples;
    count_ = std::min(count_ + 1, kSamples);
  }
}

bool StampClock::rate(double* rate) const
{
  if (!measure_rate_)
  {
    *rate = 1.0;
    return true;
  }
  if (!have_last_)
    return false;
  // The newest recorded reading at least kMinBaseline old: long enough that /clock's
  // quantisation (a step of ~15 ms) costs little, short enough to follow a rate change.
  for (std::size_t i = 0; i < count_; ++i)
  {
    const Sample& s = samples_[(head_ + kSamples - 1 - i) % kSamples];
    const double dt = last_.steady - s.steady;
    if (dt >= kMinBaseline)
    {
      *rate = std::clamp((last_.stamp - s.stamp) / dt, 0.0, kMaxRate);
      return true;
    }
  }
  return false;
}

StampClock::Result StampClock::stamp(double steady_now, double stamp_now, double steady_age, double offset,
                                     double* back)
{
  observe(steady_now, stamp_now);
  if (stamp_now <= 0.0)
    return Result::kNoClock;
  double r = 0.0;
  if (!rate(&r))
    return Result::kNoRate;
  // Never later than now, whatever the offset's sign.
  const double b = std::max(r * std::max(steady_age, 0.0) + offset, 0.0);
  if (stamp_now - b <= 0.0)
    return Result::kNoClock;
  *back = b;
  return Result::kStamped;
}

}  // namespace sick_lms_driver
