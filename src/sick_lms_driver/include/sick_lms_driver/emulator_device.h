/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file emulator_device.h
/// \brief The emulated LMS 2xx device (ROS-free, no pty, no clock reads: time is
/// passed in): command parsing and answers, device state, the scan stream on the
/// device's own timeline, and the unplug schedule.
#ifndef SICK_LMS_DRIVER_EMULATOR_DEVICE_H
#define SICK_LMS_DRIVER_EMULATOR_DEVICE_H

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include "sick_lms_driver/emulator_options.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"
#include "sick_lms_driver/wire_pacer.h"

namespace sick_lms_driver
{
/// \brief Which B0h stream the device sends.
enum class StreamMode
{
  kOff,      ///< values on request only
  kFull,     ///< 20h 24h: complete scans
  kPartial,  ///< 20h 2Ah: interlaced partial scans, one rotation per telegram
};

/// \brief The emulated LMS291.
///
/// Bytes from the host go in through receive(); answers and the scan stream go out
/// through the device's WirePacer, which a caller pumps into a WireEnd (a pty, or a
/// test's buffer). The device starts as a powered-on unit: options.baud (9600 by
/// default), values on request, variant 180 deg / 0.5 deg, cm, status byte 0x10.
class DeviceModel : private WireListener
{
public:
  /// \param options  settings (type, baud, address, faults, unplug schedule, seed)
  /// \param counters where the device and its line count
  DeviceModel(const EmulatorOptions& options, EmulatorCounters& counters);
  DeviceModel(const DeviceModel&) = delete;
  DeviceModel& operator=(const DeviceModel&) = delete;

  /// \brief Start the device's timeline at \p now [s] (rotation 0); send 90h if options.send_power_on.
  void start(double now);

  /// \brief A new line (pty created): drop any partial request and all queued output.
  void lineReset(double now);

  /// \brief Bytes from the host, sent at \p host_baud [Bd], read at \p now [s].
  void receive(const uint8_t* bytes, std::size_t n, uint32_t host_baud, double now);

  /// \brief Advance the device to \p now [s]: the 90h after a reset, the next streamed scan.
  /// \return when it next has something to do [s]
  double tick(double now);

  /// \brief Write what the line carries by \p now [s] to \p end.
  /// \return when to pump again [s]
  double pump(double now, WireEnd& end) { return pacer_.pump(now, end); }

  /// \brief Replace the range source (default OrchardScene). Thread-safe.
  void setRangeSource(std::shared_ptr<RangeSource> source);

  /// \brief Ask for an unplug of \p seconds [s] (thread-safe); takeUnplug() reports it.
  void requestUnplug(double seconds);

  /// \brief An unplug due by \p now [s]: a requested one, or options.unplug_at after start.
  /// \return its duration [s], or < 0 if none is due
  double takeUnplug(double now);

  /// \return when the scheduled unplug is due [s] (+inf if none is pending)
  double nextUnplugAt() const;

  /// \return the device's rate [Bd] (thread-safe)
  uint32_t baud() const { return baud_.load(); }

  /// \return the stream the device sends
  StreamMode stream() const { return stream_; }

  /// \return the operating mode (20h sub-command) the device is in; 00h in installation mode
  uint8_t operatingMode() const;

  /// \return the scanning angle [deg]
  uint16_t angle() const { return angle_deg_; }

  /// \return the angular resolution [1/100 deg]
  uint16_t resolutionCentideg() const { return resolution_centideg_; }

  /// \return the configuration block (units, measuring mode, real-time indices)
  const ConfigBlock& config() const { return config_; }

  /// \return the permanent-baud flag (66h)
  bool permanentBaud() const { return permanent_baud_; }

  /// \return the status byte of a healthy unit (0x10), the base of every telegram's
  static uint8_t statusByte();

  /// \brief Set the fault bits ORed into every status byte from now on (thread-safe).
  /// \param flags bits within kStatusFlagsMask (others are ignored)
  void setStatusFlags(uint8_t flags) { status_flags_.store(flags & kStatusFlagsMask); }

  /// \return the status byte sent now: statusByte() | the flags set
  uint8_t currentStatus() const { return static_cast<uint8_t>(statusByte() | status_flags_.load()); }

private:
  // WireListener
  uint32_t deviceBaud() const override { return baud_.load(); }
  void switchBaud(uint32_t baud) override { baud_.store(baud); }
  void powerOnAfter(double now) override;

  void reply(const std::vector<uint8_t>& payload, double now, uint32_t baud_after = 0, bool power_on_after = false);
  void replyBlock(uint8_t code, const uint8_t* data, std::size_t n, double now);
  void incorrect(double now);
  std::vector<uint8_t> statusBlock() const;
  void handleRequest(const TelegramView& t, double now);
  void handleSwitchMode(const TelegramView& t, double now);
  int rotationsPerStreamedScan() const;
  uint64_t completedRotations(double now) const;
  Frame buildScan(bool partial, uint64_t rotation);
  void enqueueScanTelegram(bool partial, uint64_t rotation, double now);
  void startStream(StreamMode m, double now);
  double streamTick(double now);
  void sendPowerOn(double now);

  const EmulatorOptions opt_;
  EmulatorCounters& counters_;
  std::mt19937 rng_;
  WirePacer pacer_;
  TelegramDecoder decoder_;
  std::atomic<uint32_t> baud_;

  mutable std::mutex source_mutex_;
  std::shared_ptr<RangeSource> source_;

  double t_start_ = 0.0;
  uint8_t operating_mode_;
  bool installation_ = false;
  uint16_t angle_deg_ = 180;
  uint16_t resolution_centideg_ = 50;
  ConfigBlock config_;
  bool permanent_baud_ = false;
  StreamMode stream_ = StreamMode::kOff;
  uint64_t last_sent_rotation_ = 0;
  uint8_t telegram_index_ = 0;
  uint64_t scans_built_ = 0;
  double power_on_at_ = -1.0;
  std::vector<uint8_t> garbage_;  // reused burst buffer

  std::atomic<double> unplug_request_{ -1.0 };
  std::atomic<uint8_t> status_flags_{ 0 };
  bool auto_unplug_done_ = false;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_DEVICE_H
