/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LMS_DRIVER_H
#define SICK_LMS_DRIVER_LMS_DRIVER_H

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/serial_port.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{
/// Settings of one LMS 2xx on one serial port.
struct LmsDriverConfig
{
  std::string port = "/dev/ttyUSB0";  ///< serial device path
  int baud = 38400;                   ///< desired line rate [Bd]: 9600, 19200, 38400 or 500000
  int angle = 180;                    ///< scanning angle [deg]: 100 or 180
  double resolution = 1.0;            ///< angular resolution [deg]: 1.0, 0.5 or 0.25
  Units units = Units::kCm;           ///< range units on the wire (cm: 81.83 m, mm: 8.183 m)
  int address = 0;                    ///< unit address 0..127 (0 = default)
  double ack_timeout = 0.1;           ///< wait for ACK/NAK [s] (listing: <= 60 ms, plus USB latency)
  double reply_timeout = 1.0;         ///< default wait for a framed reply [s]
  double mode_timeout = 3.0;          ///< wait for A0h after an operating-mode change [s]
  double config_timeout = 15.0;       ///< wait for F7h after a 77h EEPROM write [s]
  int retries = 3;                    ///< tries per request (after NAK, missing ACK or timeout)
  double backoff_min = 0.1;           ///< first pause before reconnecting [s]
  double backoff_max = 0.5;           ///< longest pause before reconnecting [s]
  double stall_min = 0.5;             ///< a stream is stalled after max(stall_min, 5 periods) [s]
};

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
  std::vector<float> ranges;  ///< [m]; +Inf = no return (beyond max range), NaN = invalid code
  double angle_min = 0.0;     ///< angle of ranges[0] [rad], 0 ahead, counter-clockwise positive
  double angle_increment = 0.0;  ///< [rad]
  double scan_time = 0.0;        ///< time from one scan to the next one of the device [s]
  double time_increment = 0.0;   ///< time between two beams [s]; 0 if the beams of one scan come
                                 ///< from different mirror rotations (0.5/0.25 deg)
  double range_max = 0.0;        ///< largest valid range in these units [m]
  SerialPort::Clock::time_point first_byte_time;  ///< arrival of the telegram's first byte
  uint8_t status = 0;                             ///< device status byte of the telegram
};

/// Counters and device facts for diagnostics. A snapshot; counters are monotonic.
struct LmsDriverStatus
{
  DriverState state = DriverState::kStopped;
  uint64_t scans = 0;             ///< scans delivered to the callback
  uint64_t crc_errors = 0;        ///< telegrams dropped for a bad CRC
  uint64_t naks = 0;              ///< NAKs received for our requests
  uint64_t resyncs = 0;           ///< times the decoder lost and regained frame sync
  uint64_t bytes_discarded = 0;   ///< garbage bytes skipped
  uint64_t timeouts = 0;          ///< request timeouts and stream stalls
  uint64_t reconnects = 0;        ///< connections re-established after a loss
  uint64_t connection_losses = 0; ///< losses (EIO/EOF/hang-up, or stalls)
  bool status_valid = false;      ///< a status byte has been seen
  uint8_t device_status = 0;      ///< last status byte (bit 7 pollution, bit 6 implausible, bits 0-2 level)
  std::string type;               ///< BAh type string, e.g. "LMS291;S05..."
  std::string software_version;   ///< from B1h
  int baud = 0;                   ///< current line rate [Bd] (0 while disconnected)
  int angle = 0;                  ///< device scanning angle [deg]
  double resolution = 0.0;        ///< device resolution [deg]
  Units units = Units::kCm;       ///< device units
  bool permanent_baud = false;    ///< the B1h permanent-baud flag (66h; never set by this driver)
  std::string last_error;         ///< why the last connection attempt or stream ended
  double seconds_since_scan = -1.0;  ///< age of the newest scan [s] (-1: none yet)
};

/**
 * The LMS 2xx driver state machine (ROS-free), running in its own thread.
 *
 * open -> baud detection (desired rate, then 9600, 19200, 38400, 500k; at
 * each, 20h 25h then a 31h probe) -> 20h 4xh switch (A0h at the old rate) ->
 * 3Ah type, 31h status -> 3Bh variant only if it differs -> 74h config, and
 * 77h (installation mode first) only if the units differ -> 20h 24h, or 20h
 * 2Ah (interlaced rotations merged) for 0.25 deg at 180 deg -> stream. On EIO/EOF, a hang-up
 * or a stalled stream it closes, backs off and starts over. 66h is never sent.
 */
class LmsDriver
{
public:
  using ScanCallback = std::function<void(const LmsScan&)>;

  /**
   * @param config settings; check them with validate() first
   * @param on_scan called from the driver thread for every complete scan
   */
  LmsDriver(const LmsDriverConfig& config, ScanCallback on_scan);
  ~LmsDriver();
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

  /// The configuration in use.
  const LmsDriverConfig& config() const
  {
    return config_;
  }

  /**
   * Checks a configuration.
   * @return the name of the first bad setting ("baud", "angle", "resolution",
   *         "address", "port"), with the reason after a colon; empty if all are valid
   */
  static std::string validate(const LmsDriverConfig& config);

  /// Values per complete scan: angle / resolution + 1.
  static int valuesPerScan(int angle, double resolution);

  /// Mirror rotations per complete scan: 1, 2 or 4 for 1, 0.5, 0.25 deg.
  static int rotationsPerScan(double resolution);

  /// True if the driver streams interlaced partial scans (20h 2Ah) for this config
  /// (180 deg at 0.25 deg only; everything else is a complete scan, 20h 24h).
  static bool usesInterlaced(int angle, double resolution);

  /// Bytes on the wire per B0h telegram of this config (2N + 10).
  static int frameBytes(int angle, double resolution);

  /// Native full-scan rate of the device for this config [Hz] (75.08 Hz / rotations).
  static double nativeRate(int angle, double resolution);

  /// Scan rate the line can carry, baud / (10 * frame bytes), per assembled scan [Hz].
  static double linkRate(int angle, double resolution, int baud);

  /// min(nativeRate, linkRate): the rate to expect on the output [Hz].
  static double expectedRate(int angle, double resolution, int baud);

  /// Largest valid range for the units [m]: 81.83 (cm) or 8.183 (mm).
  static double rangeMax(Units units);

private:
  enum class Outcome
  {
    kOk,
    kTimeout,
    kNak,
    kRejected,    // 92h, or a reply saying "not possible"
    kDeviceLost,
    kStopping,
  };

  struct Reply
  {
    std::vector<uint8_t> bytes;  // STX .. CRC of the matching reply
    TelegramView view() const
    {
      return TelegramView(bytes.data(), bytes.size(), true);
    }
  };

  void run();
  bool connectOnce();
  bool detectBaud();
  bool probeAt(int baud);
  bool configure();
  void stream();
  bool switchBaud(int baud);
  Outcome request(const Frame& frame, uint8_t reply_code, double reply_timeout, Reply* reply, int tries);
  Outcome requestOnce(const Frame& frame, uint8_t reply_code, double reply_timeout, Reply* reply);
  Outcome readSome(double timeout_s);
  void handleTelegram(const TelegramView& t);
  void deliverScan(const AssembledScan& scan, SerialPort::Clock::time_point first_byte);
  void setState(DriverState s);
  void setError(const std::string& e);
  void noteStatusByte(uint8_t s);
  bool sleepInterruptible(double seconds);
  SerialPort::Clock::time_point arrivalOf(uint64_t offset) const;
  void syncDecoderStats();

  LmsDriverConfig config_;
  ScanCallback on_scan_;
  uint8_t measuring_mode_ = 0;

  SerialPort port_;
  TelegramDecoder decoder_;
  ScanAssembler assembler_;
  ScanData scan_data_;
  AssembledScan assembled_;
  LmsScan out_scan_;
  std::vector<uint8_t> rx_;  // read buffer

  // Arrival bookkeeping: one mark per read() chunk, so the arrival of any recent byte
  // (by its offset in the received stream) can be estimated.
  struct ChunkMark
  {
    uint64_t start = 0;                  // stream offset of the chunk's first byte
    std::size_t size = 0;                // bytes in the chunk
    SerialPort::Clock::time_point read;  // when read() returned it
    SerialPort::Clock::time_point prev;  // when the previous read() returned
  };
  static constexpr std::size_t kMarks = 1024;
  std::vector<ChunkMark> marks_;
  std::size_t mark_next_ = 0;
  std::size_t mark_count_ = 0;
  uint64_t stream_offset_ = 0;  // bytes received so far
  uint64_t event_offset_ = 0;   // stream offset of the byte that completed the current event
  SerialPort::Clock::time_point prev_read_;
  double byte_seconds_ = 10.0 / 38400.0;
  // First-byte time of the scan being assembled from partial telegrams.
  SerialPort::Clock::time_point scan_first_byte_;
  bool scan_first_byte_valid_ = false;

  // Request matching, used while a request is outstanding.
  uint8_t wanted_reply_ = 0;
  bool got_reply_ = false;
  bool got_ack_ = false;
  bool got_nak_ = false;
  bool got_incorrect_ = false;
  Reply* reply_out_ = nullptr;
  bool streaming_ = false;
  SerialPort::Clock::time_point last_scan_time_;  // newest scan, or the last stall check
  SerialPort::Clock::time_point last_delivery_;   // newest scan
  bool ever_connected_ = false;
  bool detecting_ = false;  // probing baud rates: timeouts are expected

  std::atomic<bool> stop_{ false };
  std::thread thread_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;

  mutable std::mutex status_mutex_;
  LmsDriverStatus status_;
  uint64_t decoder_crc_base_ = 0;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LMS_DRIVER_H
