/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/lms_driver.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/line_speed.h"

namespace sick_lms_driver
{
namespace
{
using Clock = ArrivalClock::Clock;

double secondsBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

constexpr double kReadSlice = 0.1;  // longest single wait while streaming, so stop() is prompt [s]
}  // namespace

const char* toString(DriverState state)
{
  static const char* const kNames[] = { "stopped", "disconnected", "connecting", "configuring", "streaming" };
  const auto i = static_cast<std::size_t>(state);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

std::string validateConfig(const LmsDriverConfig& c)
{
  if (c.port.empty())
    return "port: must not be empty";
  if (!isLmsBaud(c.baud))
    return "baud: must be one of 9600|19200|38400|500000, got " + std::to_string(c.baud);
  if (c.angle != 100 && c.angle != 180)
    return "angle: must be 100 or 180, got " + std::to_string(c.angle);
  if (!sameResolution(c.resolution, 1.0) && !sameResolution(c.resolution, 0.5) && !sameResolution(c.resolution, 0.25))
  {
    std::ostringstream s;
    s << "resolution: must be 1.0, 0.5 or 0.25, got " << c.resolution;
    return s.str();
  }
  if (c.address < 0 || c.address > 127)
    return "address: must be in 0..127, got " + std::to_string(c.address);
  if (!(c.ack_timeout > 0.0) || !(c.reply_timeout > 0.0) || !(c.mode_timeout > 0.0) || !(c.config_timeout > 0.0))
    return "timeouts: must be > 0";
  if (c.retries < 1)
    return "retries: must be >= 1";
  if (c.baud_attempts < 1 || c.baud_attempts > 100)
    return "baud_attempts: must be in 1..100, got " + std::to_string(c.baud_attempts);
  return std::string();
}

double LmsDriver::rangeMax(Units units)
{
  // 8183 counts is the largest valid code of the 13-bit range modes.
  return 8182.0 * metresPerCount(units);
}

// ------------------------------------------------------------------ life cycle

LmsDriver::LmsDriver(const LmsDriverConfig& config, ScanCallback on_scan)
  : config_(config)
  , on_scan_(std::move(on_scan))
  , link_(static_cast<uint8_t>(config_.address), stop_, *this)
  , sequence_(config_, link_, stop_, *this)
  , assembler_(config.resolution)
{
  out_scan_.ranges.reserve(kMaxScanValues);
}

LmsDriver::~LmsDriver() { stop(); }

void LmsDriver::start()
{
  if (thread_.joinable())
    return;
  stop_.clear();
  setState(DriverState::kDisconnected);
  thread_ = std::thread([this] { run(); });
}

void LmsDriver::stop()
{
  stop_.request();
  if (thread_.joinable())
    thread_.join();
  setState(DriverState::kStopped);
}

LmsDriverStatus LmsDriver::status() const
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  LmsDriverStatus s = status_;
  if (s.scans > 0)
    s.seconds_since_scan = secondsBetween(last_delivery_, Clock::now());
  return s;
}

void LmsDriver::setState(DriverState s)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.state = s;
  if (s == DriverState::kDisconnected || s == DriverState::kStopped)
    status_.baud = 0;
}

void LmsDriver::setError(const std::string& e)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.last_error = e;
}

void LmsDriver::run()
{
  Backoff backoff(config_.backoff_min, config_.backoff_max);
  for (;;)
  {
    setState(DriverState::kConnecting);
    const Outcome connected = sequence_.connect();
    if (connected == Outcome::kStopping)
      break;
    const bool streamed = connected == Outcome::kOk;
    if (streamed)
    {
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        if (ever_connected_)
          ++status_.reconnects;
        status_.last_error.clear();
      }
      ever_connected_ = true;
      setState(DriverState::kStreaming);
      if (stream() == Outcome::kStopping || stop_.requested())
        break;
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.connection_losses;
    }
    link_.close();
    streaming_ = false;
    setState(DriverState::kDisconnected);
    if (!stop_.sleepFor(backoff.next(streamed)))
      break;
  }
  // Leave the unit quiet: 20h 25h, without waiting for more than a moment.
  link_.quiesce();
  link_.close();
  streaming_ = false;
}

// ------------------------------------------------------------------ observers

void LmsDriver::onStatusByte(uint8_t s)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.device_status = s;
  status_.status_valid = true;
}

void LmsDriver::onDecoderStats(const DecoderStats& d)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.crc_errors = d.crc_errors;
  status_.resyncs = d.resyncs;
  status_.bytes_discarded = d.bytes_discarded;
  status_.naks = d.naks;
}

void LmsDriver::onRequestTimeout()
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  ++status_.timeouts;
}

void LmsDriver::onError(const std::string& error) { setError(error); }

void LmsDriver::onFacts(const DeviceFacts& f)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  static_cast<DeviceFacts&>(status_) = f;
}

void LmsDriver::onConfiguring() { setState(DriverState::kConfiguring); }

void LmsDriver::onStreamStart(bool starting, uint8_t measuring_mode)
{
  measuring_mode_ = measuring_mode;
  if (starting)
  {
    assembler_.setResolution(config_.resolution);
    assembler_.reset();
    scan_first_byte_valid_ = false;
  }
  // B0h may follow the A0h immediately.
  streaming_ = starting;
}

// ------------------------------------------------------------------ scans

void LmsDriver::onTelegram(const TelegramView& t, Clock::time_point first)
{
  if (!streaming_ || t.command() != kReplyValues)
    return;
  if (!decodeScan(t, measuring_mode_, &scan_data_))
    return;
  const CountWord& cw = scan_data_.count_word;
  if (!cw.partial)
  {
    if (assembler_.add(scan_data_, &assembled_))
      deliverScan(assembled_, first);
    return;
  }
  // An interlaced scan is stamped with the first byte of its first rotation.
  if (cw.raster == 0)
  {
    scan_first_byte_ = first;
    scan_first_byte_valid_ = true;
  }
  if (assembler_.add(scan_data_, &assembled_) && scan_first_byte_valid_)
  {
    deliverScan(assembled_, assembled_.rotations > 1 ? scan_first_byte_ : first);
    scan_first_byte_valid_ = false;
  }
}

void LmsDriver::deliverScan(const AssembledScan& scan, Clock::time_point first_byte)
{
  out_scan_.ranges.assign(scan.ranges.begin(), scan.ranges.begin() + scan.size);
  out_scan_.angle_min = scan.angle_min;
  out_scan_.angle_increment = scan.angle_increment;
  // The device spends one mirror rotation per 1 deg raster: a 0.5 deg scan takes two.
  const double increment_deg = scan.angle_increment * 180.0 / M_PI;
  const int rotations = scan.interlaced ? static_cast<int>(scan.rotations) : rotationsPerScan(increment_deg);
  out_scan_.scan_time = scanTime(rotations);
  // Neighbouring beams of a multi-rotation scan come from different rotations.
  out_scan_.time_increment = rotations == 1 ? beamTime() : 0.0;
  out_scan_.range_max = rangeMax(scan.units);
  out_scan_.first_byte_time = first_byte;
  out_scan_.status = scan.status;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    ++status_.scans;
    status_.units = scan.units;
    last_scan_time_ = Clock::now();
    last_delivery_ = last_scan_time_;
  }
  if (on_scan_)
    on_scan_(out_scan_);
}

Outcome LmsDriver::stream()
{
  // The rate actually run at: the desired one, or its fallback.
  const double expected = expectedRate(config_.angle, config_.resolution, sequence_.targetBaud());
  const double stall = std::max(config_.stall_min, 5.0 / expected);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_scan_time_ = Clock::now();
  }
  int stalls = 0;
  uint64_t scans_at_stall = 0;
  for (;;)
  {
    link_.setLineRate(line_rate_.load());
    Outcome o = link_.readSome(kReadSlice);
    if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
      return o;
    Clock::time_point last;
    uint64_t scans;
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      last = last_scan_time_;
      scans = status_.scans;
    }
    if (scans != scans_at_stall)
      stalls = 0;
    if (secondsBetween(last, Clock::now()) <= stall)
      continue;
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.timeouts;
      last_scan_time_ = Clock::now();
    }
    scans_at_stall = scans;
    if (++stalls >= 2)
    {
      setError("no scan for " + std::to_string(2.0 * stall) + " s");
      return Outcome::kTimeout;
    }
    // First stall: the unit may have missed the mode change or dropped out of it; ask again.
    ReplyFrame r;
    o = link_.request(sequence_.startFrame(), kReplySwitchMode, config_.mode_timeout, &r, 1);
    if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
      return o;
  }
}

}  // namespace sick_lms_driver
