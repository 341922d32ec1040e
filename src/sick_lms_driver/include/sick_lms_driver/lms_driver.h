/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LMS_DRIVER_H
#define SICK_LMS_DRIVER_LMS_DRIVER_H

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sick_lms_driver/arrival_clock.h"
#include "sick_lms_driver/connect_sequence.h"
#include "sick_lms_driver/lms_driver_config.h"
#include "sick_lms_driver/lms_link.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/scan_timing.h"

namespace sick_lms_driver
{
/// Life cycle of the connection.
enum class DriverState
{
  kStopped,       ///< not started, or stop() returned
  kDisconnected,  ///< port closed or lost; waiting to retry
  kConnecting,    ///< finding the device's baud rate
  kConfiguring,   ///< switching rate, reading type/status, setting variant and units
  kStreaming,     ///< scans are arriving
};

/// Returns "stopped", "disconnected", "connecting", "configuring" or "streaming".
const char* toString(DriverState state);

/// One complete scan in REP 103/117 terms.
struct LmsScan
{
  std::vector<float> ranges;                        ///< [m]; +Inf = no return (beyond max range), NaN = invalid code
  double angle_min = 0.0;                           ///< angle of ranges[0] [rad], 0 ahead, counter-clockwise positive
  double angle_increment = 0.0;                     ///< [rad]
  double scan_time = 0.0;                           ///< time from one scan to the next one of the device [s]
  double time_increment = 0.0;                      ///< time between two beams [s]; 0 if the beams of one scan come
                                                    ///< from different mirror rotations (0.5/0.25 deg)
  double range_max = 0.0;                           ///< largest valid range in these units [m]
  ArrivalClock::Clock::time_point first_byte_time;  ///< arrival of the telegram's first byte
  uint8_t status = 0;                               ///< device status byte of the telegram
};

/// Counters and device facts for diagnostics. A snapshot; counters are monotonic. The device
/// facts (baud: current line rate, 0 while disconnected; type, software_version, angle,
/// resolution, units, permanent_baud) are those of DeviceFacts.
struct LmsDriverStatus : DeviceFacts
{
  DriverState state = DriverState::kStopped;
  uint64_t scans = 0;                ///< scans delivered to the callback
  uint64_t crc_errors = 0;           ///< telegrams dropped for a bad CRC
  uint64_t naks = 0;                 ///< NAKs received for our requests
  uint64_t resyncs = 0;              ///< times the decoder lost and regained frame sync
  uint64_t bytes_discarded = 0;      ///< garbage bytes skipped
  uint64_t timeouts = 0;             ///< request timeouts and stream stalls
  uint64_t reconnects = 0;           ///< connections re-established after a loss
  uint64_t connection_losses = 0;    ///< losses (EIO/EOF/hang-up, or stalls)
  bool status_valid = false;         ///< a status byte has been seen
  uint8_t device_status = 0;         ///< last status byte (bit 7 pollution, bit 6 implausible, bits 0-2 level)
  std::string last_error;            ///< why the last connection attempt or stream ended
  double seconds_since_scan = -1.0;  ///< age of the newest scan [s] (-1: none yet)
};

/**
 * The LMS 2xx driver (ROS-free), running in its own thread: composes the
 * transaction layer (LmsLink, with its ArrivalClock), the connect sequence
 * (ConnectSequence) and the reconnect back-off (Backoff), and turns the
 * streamed B0h telegrams into scans.
 *
 * Loop: connect (baud detection, switch, configuration, stream start; see
 * ConnectSequence) -> stream until EIO/EOF, a hang-up or a stalled stream ->
 * close, back off, start over. Every step returns an Outcome; kStopping
 * (stop() was called) unwinds to the thread's end, which sends 20h 25h.
 * Per telegram nothing is allocated: the scan handed to the callback is a
 * member reused for every scan.
 */
class LmsDriver : private LinkListener, private ConnectObserver
{
public:
  using ScanCallback = std::function<void(const LmsScan&)>;

  /**
   * @param config settings; check them with validate() first
   * @param on_scan called from the driver thread for every complete scan
   */
  LmsDriver(const LmsDriverConfig& config, ScanCallback on_scan);
  ~LmsDriver() override;
  LmsDriver(const LmsDriver&) = delete;
  LmsDriver& operator=(const LmsDriver&) = delete;

  /// Starts the driver thread (no-op if running).
  void start();

  /**
   * Stops the thread: sends 20h 25h if the port is alive, closes it, joins.
   * Returns within about 0.5 s whatever the device does.
   */
  void stop();

  /// A snapshot of counters and device facts (thread-safe).
  LmsDriverStatus status() const;

  /**
   * Sets how fast the line's clock runs against the steady clock [line s per steady s]
   * (thread-safe; applied before the next read). 1 (the default) for a real LMS; for
   * an emulator that paces its line on simulated time, the simulation's rate, so that
   * the first byte of a telegram is dated byte time / rate steady seconds per byte back.
   */
  void setLineRate(double rate) { line_rate_.store(rate); }

  /// The configuration in use.
  const LmsDriverConfig& config() const { return config_; }

  /**
   * Checks a configuration (see validateConfig()).
   * @return the name of the first bad setting ("baud", "angle", "resolution",
   *         "address", "port"), with the reason after a colon; empty if all are valid
   */
  static std::string validate(const LmsDriverConfig& config) { return validateConfig(config); }

  /// Largest valid range for the units [m]: 81.82 (cm) or 8.182 (mm).
  static double rangeMax(Units units);

private:
  void run();
  Outcome stream();
  void deliverScan(const AssembledScan& scan, ArrivalClock::Clock::time_point first_byte);
  void setState(DriverState s);
  void setError(const std::string& e);

  // LinkListener
  void onStatusByte(uint8_t status) override;
  void onTelegram(const TelegramView& telegram, ArrivalClock::Clock::time_point first_byte) override;
  void onDecoderStats(const DecoderStats& stats) override;
  void onRequestTimeout() override;
  void onError(const std::string& error) override;
  // ConnectObserver
  void onFacts(const DeviceFacts& facts) override;
  void onConfiguring() override;
  void onStreamStart(bool starting, uint8_t measuring_mode) override;

  LmsDriverConfig config_;
  ScanCallback on_scan_;
  StopSignal stop_;
  LmsLink link_;
  ConnectSequence sequence_;

  // Scan assembly, used by the driver thread only.
  uint8_t measuring_mode_ = 0;
  bool streaming_ = false;
  ScanAssembler assembler_;
  ScanData scan_data_;
  AssembledScan assembled_;
  LmsScan out_scan_;
  // First-byte time of the scan being assembled from partial telegrams.
  ArrivalClock::Clock::time_point scan_first_byte_;
  bool scan_first_byte_valid_ = false;
  bool ever_connected_ = false;

  std::thread thread_;
  std::atomic<double> line_rate_{ 1.0 };

  mutable std::mutex status_mutex_;
  LmsDriverStatus status_;
  ArrivalClock::Clock::time_point last_scan_time_;  // newest scan, or the last stall check
  ArrivalClock::Clock::time_point last_delivery_;   // newest scan
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LMS_DRIVER_H
