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
  int target_baud = 0;           ///< rate the driver switches the device to [Bd] (the desired one, or the fallback)
  int baud_switch_failures = 0;  ///< failed switches to a rate so far (refused, or silent at the new rate)
};

/**
 * Which line rate to run at when switches fail (ROS-free): the desired rate until
 * `attempts` switches to it in a row have failed, then the next lower LMS rate
 * (500000 -> 38400 -> 19200 -> 9600), again with `attempts` tries each. A serial adapter
 * that cannot do 500000 Bd so ends at 38400 Bd, the highest rate that answers. A
 * fallback holds for the driver's life (restart it to try the desired rate again).
 */
class BaudFallback
{
public:
  /// @param desired rate wanted [Bd] (an LMS rate); @param attempts failed switches before falling back (>= 1)
  BaudFallback(int desired, int attempts) : desired_(desired), target_(desired), attempts_(attempts) {}

  /// The rate to switch to now [Bd].
  int target() const { return target_; }
  /// The desired rate [Bd].
  int desired() const { return desired_; }
  /// True once the target is below the desired rate.
  bool fellBack() const { return target_ != desired_; }
  /// Failed switches so far, all rates [count].
  int failures() const { return total_failures_; }

  /// A switch to target() worked: its count of failures in a row restarts.
  void switchOk() { in_a_row_ = 0; }

  /**
   * A switch to target() failed (refused, or no answer at the new rate).
   * @return true if this failure moved the target to the next lower rate
   */
  bool switchFailed();

private:
  int desired_;
  int target_;
  int attempts_;
  int in_a_row_ = 0;
  int total_failures_ = 0;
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
 * 20h 25h, then a 31h probe) -> 20h 4xh switch (A0h at the old rate; after
 * config.baud_attempts failed switches the next lower rate, see BaudFallback) -> 31h status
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

  /// The rate the sequence switches the device to [Bd] (the desired rate or its fallback).
  int targetBaud() const { return fallback_.target(); }

private:
  Outcome detectBaud();
  Outcome probeAt(int baud);
  Outcome switchBaud(int baud);
  Outcome configure();
  Outcome fail(const std::string& what, Outcome o);
  Outcome switchFailed(int baud, Outcome o);
  void takeStatus(int baud, const StatusReply& status);

  const LmsDriverConfig& config_;
  LmsLink& link_;
  StopSignal& stop_;
  ConnectObserver& observer_;
  DeviceFacts facts_;
  BaudFallback fallback_;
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
