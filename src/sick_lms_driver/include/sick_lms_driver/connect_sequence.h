/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_CONNECT_SEQUENCE_H
#define SICK_LMS_DRIVER_CONNECT_SEQUENCE_H

#include <cstdint>
#include <string>

#include "sick_lms_driver/lms_driver_config.h"
#include "sick_lms_driver/lms_link.h"
#include "sick_lms_driver/replies.h"

namespace sick_lms_driver
{
/// What the connect sequence learnt about the device.
struct DeviceFacts
{
  int baud = 0;                  ///< rate the device answers at [Bd]
  std::string type;              ///< BAh type string (empty until 3Ah answered)
  std::string software_version;  ///< from B1h
  int angle = 0;                 ///< scanning angle [deg]
  double resolution = 0.0;       ///< resolution [deg]
  Units units = Units::kCm;      ///< range units
  bool permanent_baud = false;   ///< the B1h permanent-baud flag
};

/// What the connect sequence reports while it runs (from the driver thread).
class ConnectObserver
{
public:
  virtual ~ConnectObserver() = default;
  /// The device facts changed (rate found, status, type, variant or units read or set).
  virtual void onFacts(const DeviceFacts& facts) = 0;
  /// The rate was found; configuration starts.
  virtual void onConfiguring() = 0;
  /**
   * The stream is about to be started (true: B0h may follow the A0h at once) or its
   * start failed (false).
   * @param measuring_mode the device's measuring mode, for decoding B0h
   */
  virtual void onStreamStart(bool starting, uint8_t measuring_mode) = 0;
  /// Why the sequence failed.
  virtual void onError(const std::string& error) = 0;
};

/**
 * The LMS 2xx connect sequence on an LmsLink (ROS-free).
 *
 * Baud detection (the desired rate first, then 9600, 19200, 38400, 500000; at each
 * 20h 25h, then a 31h probe) -> 20h 4xh switch (A0h at the old rate) -> 31h status
 * and 3Ah type at the final rate -> 3Bh variant only if it differs -> 74h
 * configuration read, and 77h (installation mode first, monitoring mode after) only
 * if the units differ -> 20h 24h, or 20h 2Ah for 180 deg at 0.25 deg. 66h is never sent.
 */
class ConnectSequence
{
public:
  /**
   * @param config settings (validated); must outlive the sequence
   * @param link the open line; @param stop the stop request; @param observer gets facts and errors
   */
  ConnectSequence(const LmsDriverConfig& config, LmsLink& link, StopSignal& stop, ConnectObserver& observer);

  /**
   * Opens the port and runs the sequence up to the acknowledged stream start.
   * @return kOk once the device streams; kStopping if stop() was called; the failure otherwise
   */
  Outcome connect();

  /// The start request of the configured stream: 20h 2Ah if interlaced, else 20h 24h.
  Frame startFrame() const;

private:
  Outcome detectBaud();
  Outcome probeAt(int baud);
  Outcome switchBaud(int baud);
  Outcome configure();
  Outcome fail(const std::string& what, Outcome o);
  void takeStatus(int baud, const StatusReply& status);

  const LmsDriverConfig& config_;
  LmsLink& link_;
  StopSignal& stop_;
  ConnectObserver& observer_;
  DeviceFacts facts_;
  uint8_t measuring_mode_ = 0;
};

/**
 * Pauses between connection attempts: backoff_min, doubling up to backoff_max, and
 * backoff_min again after a connection that streamed (the device is most likely back soon).
 */
class Backoff
{
public:
  /// @param min_s first pause [s]; @param max_s longest pause [s]
  Backoff(double min_s, double max_s) : min_(min_s), max_(max_s), next_(min_s) {}

  /**
   * The pause before the next attempt [s]; advances the doubling.
   * @param streamed the attempt that just ended had streamed scans
   */
  double next(bool streamed);

private:
  double min_;
  double max_;
  double next_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_CONNECT_SEQUENCE_H
