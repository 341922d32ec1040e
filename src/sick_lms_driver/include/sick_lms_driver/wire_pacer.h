/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file wire_pacer.h
/// \brief The emulated serial line of the LMS 2xx emulator: output paced to the
/// device's byte time, and the garbling of both directions when host and device
/// rates differ (ROS-free, no pty, no clock reads: time is passed in).
#ifndef SICK_LMS_DRIVER_WIRE_PACER_H
#define SICK_LMS_DRIVER_WIRE_PACER_H

#include <cstddef>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sick_lms_driver/emulator_options.h"

namespace sick_lms_driver
{
/// \brief The far end of the line: where paced bytes go, and the rate it is set to.
class WireEnd
{
public:
  virtual ~WireEnd() = default;
  /// \brief Write up to \p n bytes without blocking.
  /// \return bytes taken (the rest is kept and written later, never lost)
  virtual std::size_t write(const uint8_t* bytes, std::size_t n) = 0;
  /// \return the rate the host set [Bd] (0 if unknown)
  virtual uint32_t hostBaud() const = 0;
};

/// \brief What the line tells the device it paces for.
class WireListener
{
public:
  virtual ~WireListener() = default;
  /// \return the device's current rate [Bd]
  virtual uint32_t deviceBaud() const = 0;
  /// \brief The last byte of a segment with a rate change is leaving: switch to \p baud [Bd].
  virtual void switchBaud(uint32_t baud) = 0;
  /// \brief A segment marked power_on_after was written at \p now [s].
  virtual void powerOnAfter(double now) = 0;
};

/// \brief Output of the device, paced to its line rate.
///
/// Segments (a telegram, an ACK, a garbage burst) are written in order; by time
/// \p now the line has carried (now - line free time) / byte time bytes, written in
/// slices of 2 ms of line time. A late caller catches up at most 150 ms of line
/// time at once. Bytes a full pty refuses are kept and delivered late, never lost.
/// Written segments are kept for their buffers: nothing is allocated per telegram.
class WirePacer
{
public:
  /// \param options  drop_bytes is used
  /// \param rng      random source shared with the device (faults, garbling)
  /// \param counters bytes_dropped, mismatched_bytes
  /// \param listener the device
  WirePacer(const EmulatorOptions& options, std::mt19937& rng, EmulatorCounters& counters, WireListener& listener);

  /// \brief Drop everything queued and unwritten; the line is free from \p now [s].
  void clear(double now);

  /// \brief Queue \p n bytes.
  /// \param stream_data B0h stream data or injected garbage: dropped if a request arrives before it starts
  /// \param now         current time [s]; an idle line starts this reply now
  /// \param baud_after  switch the device to this rate as its last byte leaves (0: keep)
  /// \param power_on_after tell the device once written (a reset's 91h)
  void enqueue(const uint8_t* bytes, std::size_t n, bool stream_data, double now, uint32_t baud_after = 0,
               bool power_on_after = false);

  /// \brief Drop queued stream data not yet started (a request pre-empts it; a telegram half sent is finished).
  void dropUnsentStream();

  /// \return true if nothing is queued
  bool idle() const { return out_.empty(); }

  /// \return when the line is free of what was written [s]
  double lineFreeAt() const { return tx_free_at_; }

  /// \brief Set when the line is free [s] (the device's own timeline for a scan).
  void setLineFreeAt(double t) { tx_free_at_ = t; }

  /// \brief Write what the line can carry by \p now [s] to \p end.
  /// \return when to call again [s]
  double pump(double now, WireEnd& end);

  /// \brief Garble \p n received bytes in place if the host's rate differs from the device's.
  /// \return bytes left (about half are lost to framing errors, the rest are random)
  std::size_t garbleIncoming(uint8_t* bytes, std::size_t n, uint32_t host_baud);

private:
  struct Segment
  {
    std::vector<uint8_t> bytes;
    std::size_t offset = 0;
    bool stream = false;
    uint32_t baud_after = 0;
    bool power_on_after = false;
  };

  Segment newSegment();
  void recycle(Segment&& s);

  const EmulatorOptions& opt_;
  std::mt19937& rng_;
  EmulatorCounters& counters_;
  WireListener& listener_;
  std::deque<Segment> out_;
  std::vector<Segment> spare_;
  std::vector<uint8_t> unwritten_;
  double tx_free_at_ = 0.0;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_WIRE_PACER_H
