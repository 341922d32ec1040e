/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_ARRIVAL_CLOCK_H
#define SICK_LMS_DRIVER_ARRIVAL_CLOCK_H

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sick_lms_driver
{
/**
 * Estimates when each received byte arrived (ROS-free, no clock reads of its own).
 *
 * Every read() chunk is marked with the time read() returned it and the time the
 * previous read() returned. Within a chunk the bytes came one byte time apart up to
 * the moment read() returned, but none before the previous read() returned (it would
 * have been in that chunk). Bytes are named by their offset in the received stream.
 * Storage is fixed at construction: marking and looking up allocate nothing.
 */
class ArrivalClock
{
public:
  using Clock = std::chrono::steady_clock;

  /// Chunks remembered; older bytes are extrapolated from the oldest chunk.
  static constexpr std::size_t kMarks = 1024;

  /// @param byte_seconds time one byte takes on the line [s] (10 bits at the line rate)
  explicit ArrivalClock(double byte_seconds = 10.0 / 38400.0);

  /// Sets the time one byte takes on the line [s]; applies to later look-ups.
  void setByteSeconds(double byte_seconds) { byte_seconds_ = byte_seconds; }

  /// The time one byte takes on the line [s].
  double byteSeconds() const { return byte_seconds_; }

  /**
   * Sets how fast the line's own clock runs against the steady clock [line s per
   * steady s]: 1 for a real line; on an emulated line paced on simulated time, the
   * simulation's rate, so that a byte takes byteSeconds() / rate steady seconds.
   * Non-positive or non-finite values are taken as 1. Applies to later look-ups.
   */
  void setLineRate(double rate) { line_rate_ = (rate > 0.0 && rate < 1e6) ? rate : 1.0; }

  /// The line's clock rate [line s per steady s] (see setLineRate()).
  double lineRate() const { return line_rate_; }

  /**
   * Marks a chunk of @p size bytes that read() returned at @p read.
   * @return the stream offset of the chunk's first byte
   */
  uint64_t addChunk(std::size_t size, Clock::time_point read);

  /// Bytes received so far (the stream offset of the next byte).
  uint64_t received() const { return received_; }

  /**
   * Estimated arrival of the byte at stream @p offset: one byte time before the next
   * byte of its chunk, never before the previous read() returned. A byte older than
   * every mark is extrapolated back from the oldest chunk; with no chunk at all the
   * answer is Clock::now().
   */
  Clock::time_point arrivalOf(uint64_t offset) const;

  /**
   * Arrival of the first byte of a telegram of @p size bytes whose last byte is at
   * stream offset @p last (offset 0 if the telegram would start before the stream).
   */
  Clock::time_point firstByteOf(uint64_t last, std::size_t size) const
  {
    return arrivalOf(last + 1 >= size ? last + 1 - size : 0);
  }

private:
  struct ChunkMark
  {
    uint64_t start = 0;      // stream offset of the chunk's first byte
    std::size_t size = 0;    // bytes in the chunk
    Clock::time_point read;  // when read() returned it
    Clock::time_point prev;  // when the previous read() returned
  };

  std::vector<ChunkMark> marks_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  uint64_t received_ = 0;
  Clock::time_point prev_read_;
  double byte_seconds_;
  double line_rate_ = 1.0;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_ARRIVAL_CLOCK_H
