/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_STAMP_CLOCK_H
#define SICK_LMS_DRIVER_STAMP_CLOCK_H

#include <array>
#include <cstddef>
#include <cstdint>

namespace sick_lms_driver
{
/**
 * Turns an age measured on the steady clock into an age on the clock that stamps the
 * scans (ROS time), so that every stamp compares one clock with itself (ROS-free).
 *
 * The rule: stamp = stamp_now - back, with back = rate * steady_age + offset, where
 * rate is the stamp clock's seconds per steady second.
 * - Fixed rate (wall time): rate is exactly 1.
 * - Measured rate (simulated time): each call records a reading of both clocks; rate is
 *   the stamp clock's advance over the steady clock's between the newest reading and the
 *   newest recorded one at least kMinBaseline steady seconds older, clamped to
 *   [0, kMaxRate]. A stalled clock gives 0 (the event is stamped at stamp_now - offset).
 *   A reading where the stamp clock ran backwards, or further forwards than kMaxRate
 *   allows plus kJumpSlack, is a jump: the history restarts from that reading, and
 *   nothing is stamped until it again spans kMinBaseline.
 * - back is never negative (no stamp later than stamp_now), and an event whose stamp
 *   would not be positive (a stamp clock still at zero) is not stamped.
 */
class StampClock
{
public:
  /// Why stamp() did or did not give a stamp.
  enum class Result
  {
    kStamped,  ///< back is valid
    kNoClock,  ///< the stamp clock reads zero, or is too young to hold the stamp
    kNoRate,   ///< measured rate: the readings do not span kMinBaseline yet (start, jump)
  };

  static constexpr double kMinBaseline = 0.5;     ///< shortest rate baseline [steady s]
  static constexpr double kMaxRate = 100.0;       ///< fastest accepted stamp clock [stamp s per steady s]
  static constexpr double kJumpSlack = 0.5;       ///< forward step beyond kMaxRate taken as a jump [stamp s]
  static constexpr double kSampleSpacing = 0.05;  ///< least spacing of recorded readings [steady s]
  static constexpr std::size_t kSamples = 64;     ///< recorded readings (spans >= 3.2 steady s)

  /**
   * @param measure_rate false: the stamp clock runs exactly at the steady clock's rate
   *        (wall time); true: measure its rate from the readings (simulated time)
   */
  explicit StampClock(bool measure_rate);

  /**
   * Records a reading of both clocks (measured rate only) and computes how far before
   * @p stamp_now an event of steady-clock age @p steady_age is to be stamped.
   * @param steady_now steady clock [s]
   * @param stamp_now stamp clock read right after @p steady_now [s]; <= 0: no clock yet
   * @param steady_age age of the event on the steady clock [s] (negative is taken as 0)
   * @param offset added to the converted age [s of the stamp clock] (device latency)
   * @param back out, set when kStamped: stamp = stamp_now - back, 0 <= back < stamp_now
   *        [s of the stamp clock]
   */
  Result stamp(double steady_now, double stamp_now, double steady_age, double offset, double* back);

  /**
   * Records a reading of both clocks without stamping (measured rate only).
   * @param steady_now steady clock [s]
   * @param stamp_now stamp clock [s]; <= 0 clears the history (no clock yet)
   */
  void observe(double steady_now, double stamp_now);

  /**
   * The stamp clock's rate at the newest reading [stamp s per steady s].
   * @param rate out: 1 for a fixed rate, else the measured one in [0, kMaxRate]
   * @return false while the measured rate is unknown (readings span < kMinBaseline)
   */
  bool rate(double* rate) const;

  /// Jumps (backward, or forward beyond kMaxRate + kJumpSlack) seen so far.
  uint64_t jumps() const { return jumps_; }

private:
  struct Sample
  {
    double steady = 0.0;
    double stamp = 0.0;
  };

  void restartAt(const Sample& s);

  bool measure_rate_;
  std::array<Sample, kSamples> samples_;  // ring of recorded readings, newest at head_ - 1
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  Sample last_;  // newest reading, recorded or not
  bool have_last_ = false;
  uint64_t jumps_ = 0;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_STAMP_CLOCK_H
