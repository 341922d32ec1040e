/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/lms_driver.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sick_lms_driver/commands.h"

namespace sick_lms_driver
{
namespace
{
using Clock = SerialPort::Clock;

double secondsBetween(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

Clock::duration toDuration(double s)
{
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

bool sameResolution(double a, double b)
{
  return std::fabs(a - b) < 1e-6;
}

constexpr double kNakPause = 0.04;         // listing: wait >= 30 ms after a NAK
constexpr double kBaudSettle = 0.1;        // pause after switching the host UART
constexpr double kWriteTimeout = 0.2;      // a request is <= 16 bytes: 17 ms at 9600 Bd
constexpr double kReadSlice = 0.1;         // longest single wait, so stop() is prompt
constexpr std::size_t kReadChunk = 4096;
// Garbage that marks a wrong rate while probing: more than the tail of one frame (a port
// opened mid-telegram at the right rate discards up to a frame before it syncs).
constexpr uint64_t kNoiseBytes = kMaxFrameBytes + 64;
}  // namespace

const char* toString(DriverState state)
{
  switch (state)
  {
    case DriverState::kStopped:
      return "stopped";
    case DriverState::kDisconnected:
      return "disconnected";
    case DriverState::kConnecting:
      return "connecting";
    case DriverState::kConfiguring:
      return "configuring";
    case DriverState::kStreaming:
      return "streaming";
  }
  return "?";
}

// ------------------------------------------------------------------ static helpers

std::string LmsDriver::validate(const LmsDriverConfig& c)
{
  if (c.port.empty())
    return "port: empty";
  if (!SerialPort::isSupportedBaud(c.baud))
    return "baud: " + std::to_string(c.baud) + " is not one of 9600, 19200, 38400, 500000";
  if (c.angle != 100 && c.angle != 180)
    return "angle: " + std::to_string(c.angle) + " is not 100 or 180";
  if (!sameResolution(c.resolution, 1.0) && !sameResolution(c.resolution, 0.5) &&
      !sameResolution(c.resolution, 0.25))
  {
    std::ostringstream s;
    s << "resolution: " << c.resolution << " is not 1.0, 0.5 or 0.25";
    return s.str();
  }
  if (c.address < 0 || c.address > 127)
    return "address: " + std::to_string(c.address) + " is not in 0..127";
  if (!(c.ack_timeout > 0.0) || !(c.reply_timeout > 0.0) || !(c.mode_timeout > 0.0) || !(c.config_timeout > 0.0))
    return "timeouts: must be > 0";
  if (c.retries < 1)
    return "retries: must be >= 1";
  return std::string();
}

int LmsDriver::rotationsPerScan(double resolution)
{
  if (sameResolution(resolution, 0.25))
    return 4;
  if (sameResolution(resolution, 0.5))
    return 2;
  return 1;
}

int LmsDriver::valuesPerScan(int angle, double resolution)
{
  return static_cast<int>(std::lround(angle / resolution)) + 1;
}

bool LmsDriver::usesInterlaced(int angle, double resolution)
{
  // 180 deg at 0.25 deg does not exist as a complete scan (721 values > one telegram), so it
  // is merged from the four interlaced rotations. 180 deg at 0.5 deg is a complete scan:
  // interlaced output cycles through all four rasters, so merging the 0.00 and 0.50 rasters
  // would give one scan per four rotations instead of the device's one per two.
  return angle == 180 && rotationsPerScan(resolution) == 4;
}

int LmsDriver::frameBytes(int angle, double resolution)
{
  if (usesInterlaced(angle, resolution))
    return 2 * 181 + 10;
  return 2 * valuesPerScan(angle, resolution) + 10;
}

double LmsDriver::nativeRate(int /*angle*/, double resolution)
{
  return 1.0 / (kRotationPeriod * rotationsPerScan(resolution));
}

double LmsDriver::linkRate(int angle, double resolution, int baud)
{
  double telegrams = baud / (10.0 * frameBytes(angle, resolution));
  // Interlaced: one telegram per rotation, and a scan needs all of its rotations.
  return usesInterlaced(angle, resolution) ? telegrams / rotationsPerScan(resolution) : telegrams;
}

double LmsDriver::expectedRate(int angle, double resolution, int baud)
{
  return std::min(nativeRate(angle, resolution), linkRate(angle, resolution, baud));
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
  , decoder_(DecoderRole::kHost, static_cast<uint8_t>(config.address))
  , assembler_(config.resolution)
  , rx_(kReadChunk)
  , marks_(kMarks)
{
  out_scan_.ranges.reserve(kMaxScanValues);
}

LmsDriver::~LmsDriver()
{
  stop();
}

void LmsDriver::start()
{
  if (thread_.joinable())
    return;
  stop_ = false;
  setState(DriverState::kDisconnected);
  thread_ = std::thread([this] { run(); });
}

void LmsDriver::stop()
{
  stop_ = true;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
  }
  wake_.notify_all();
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

void LmsDriver::noteStatusByte(uint8_t s)
{
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.device_status = s;
  status_.status_valid = true;
}

void LmsDriver::syncDecoderStats()
{
  const DecoderStats& d = decoder_.stats();
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.crc_errors = d.crc_errors;
  status_.resyncs = d.resyncs;
  status_.bytes_discarded = d.bytes_discarded;
  status_.naks = d.naks;
}

bool LmsDriver::sleepInterruptible(double seconds)
{
  std::unique_lock<std::mutex> lock(wake_mutex_);
  wake_.wait_for(lock, toDuration(seconds), [this] { return stop_.load(); });
  return !stop_;
}

void LmsDriver::run()
{
  double backoff = config_.backoff_min;
  while (!stop_)
  {
    const bool streamed = connectOnce();
    if (stop_)
      break;
    if (streamed)
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.connection_losses;
    }
    port_.close();
    streaming_ = false;
    setState(DriverState::kDisconnected);
    // After a working connection the device is most likely back soon: retry quickly.
    if (streamed)
      backoff = config_.backoff_min;
    if (!sleepInterruptible(backoff))
      break;
    backoff = std::min(backoff * 2.0, config_.backoff_max);
  }
  if (port_.isOpen())
  {
    // Leave the unit quiet: 20h 25h, without waiting for more than a moment.
    Frame f = makeStopContinuous(static_cast<uint8_t>(config_.address));
    if (port_.write(f.data(), f.size, kWriteTimeout) == IoStatus::kOk)
    {
      std::size_t n = 0;
      port_.read(rx_.data(), rx_.size(), 0.05, &n);
    }
    port_.close();
  }
  streaming_ = false;
}

bool LmsDriver::connectOnce()
{
  setState(DriverState::kConnecting);
  try
  {
    port_.open(config_.port, config_.baud);
  }
  catch (const SerialError& e)
  {
    setError(e.what());
    return false;
  }
  decoder_.clear();
  assembler_.reset();
  try
  {
    if (!detectBaud())
    {
      if (!stop_)
        setError("no reply from the device at any baud rate");
      return false;
    }
    setState(DriverState::kConfiguring);
    if (!configure())
      return false;
  }
  catch (const SerialError& e)
  {
    setError(e.what());
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    if (ever_connected_)
      ++status_.reconnects;
    status_.last_error.clear();
  }
  ever_connected_ = true;
  setState(DriverState::kStreaming);
  stream();
  return true;
}

// ------------------------------------------------------------------ I/O and matching

Clock::time_point LmsDriver::arrivalOf(uint64_t offset) const
{
  // Within a chunk, bytes came one byte time apart up to the moment read() returned,
  // but none before the previous read() returned (it would have been in that chunk).
  const ChunkMark* oldest = nullptr;
  for (std::size_t i = 0; i < mark_count_; ++i)
  {
    const ChunkMark& m = marks_[(mark_next_ + kMarks - 1 - i) % kMarks];
    oldest = &m;
    if (offset >= m.start && offset < m.start + m.size)
    {
      const double back = static_cast<double>(m.start + m.size - 1 - offset) * byte_seconds_;
      return std::max(m.read - toDuration(back), m.prev);
    }
  }
  if (oldest == nullptr)
    return Clock::now();
  const double back = static_cast<double>(oldest->start + oldest->size - 1 - offset) * byte_seconds_;
  return oldest->read - toDuration(back);
}

LmsDriver::Outcome LmsDriver::readSome(double timeout_s)
{
  if (stop_)
    return Outcome::kStopping;
  std::size_t n = 0;
  IoStatus st = port_.read(rx_.data(), rx_.size(), std::min(timeout_s, kReadSlice), &n);
  if (st == IoStatus::kDeviceLost)
  {
    setError("device lost (EIO/EOF/hang-up on " + config_.port + ")");
    return Outcome::kDeviceLost;
  }
  if (st == IoStatus::kTimeout)
    return Outcome::kTimeout;
  const Clock::time_point now = Clock::now();
  ChunkMark& mark = marks_[mark_next_];
  mark.start = stream_offset_;
  mark.size = n;
  mark.read = now;
  mark.prev = prev_read_;
  mark_next_ = (mark_next_ + 1) % kMarks;
  mark_count_ = std::min(mark_count_ + 1, kMarks);
  prev_read_ = now;
  const uint8_t* p = rx_.data();
  std::size_t left = n;
  while (true)
  {
    std::size_t used = 0;
    DecodeEvent ev = decoder_.feed(p, left, &used);
    p += used;
    left -= used;
    stream_offset_ += used;
    if (ev == DecodeEvent::kNone)
      break;
    event_offset_ = stream_offset_ - 1;
    if (ev == DecodeEvent::kAck)
      got_ack_ = true;
    else if (ev == DecodeEvent::kNak)
      got_nak_ = true;
    else if (ev == DecodeEvent::kTelegram)
      handleTelegram(decoder_.telegram());
  }
  // Whatever feed() left unconsumed (none by contract) still counts as received.
  stream_offset_ += left;
  syncDecoderStats();
  return Outcome::kOk;
}

void LmsDriver::handleTelegram(const TelegramView& t)
{
  noteStatusByte(t.status());
  if (wanted_reply_ != 0)
  {
    if (t.command() == wanted_reply_)
    {
      if (reply_out_ != nullptr)
        reply_out_->bytes.assign(t.bytes(), t.bytes() + t.size());
      got_reply_ = true;
      return;
    }
    if (isIncorrectCommand(t))
    {
      got_incorrect_ = true;
      return;
    }
  }
  if (!streaming_ || t.command() != kReplyValues)
    return;
  if (!decodeScan(t, measuring_mode_, &scan_data_))
    return;
  const Clock::time_point first =
      arrivalOf(event_offset_ + 1 >= t.size() ? event_offset_ + 1 - t.size() : 0);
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
  out_scan_.scan_time = rotations * kRotationPeriod;
  // Beams of a single-rotation scan are 1 deg apart on a mirror that turns 360 deg per rotation.
  out_scan_.time_increment = rotations == 1 ? kRotationPeriod / 360.0 : 0.0;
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

LmsDriver::Outcome LmsDriver::requestOnce(const Frame& frame, uint8_t reply_code, double reply_timeout, Reply* reply)
{
  got_ack_ = got_nak_ = got_reply_ = got_incorrect_ = false;
  wanted_reply_ = reply_code;
  reply_out_ = reply;
  decoder_.setRequestPending(true);
  struct Clear
  {
    LmsDriver* d;
    ~Clear()
    {
      d->wanted_reply_ = 0;
      d->reply_out_ = nullptr;
      d->decoder_.setRequestPending(false);
    }
  } clear{ this };

  IoStatus w = port_.write(frame.data(), frame.size, kWriteTimeout);
  if (w == IoStatus::kDeviceLost)
  {
    setError("device lost (write failed on " + config_.port + ")");
    return Outcome::kDeviceLost;
  }
  if (w == IoStatus::kTimeout)
    return Outcome::kTimeout;
  const Clock::time_point sent = Clock::now();
  // Our own frame is still on the wire for size * byte time.
  Clock::time_point ack_deadline = sent + toDuration(config_.ack_timeout + frame.size * byte_seconds_);
  const Clock::time_point reply_deadline = sent + toDuration(reply_timeout + frame.size * byte_seconds_);
  // Valid telegrams mean the device talks at our rate and may be finishing a frame (a B0h
  // while streaming) before it ACKs; garbage at a wrong rate must not hold the window open.
  uint64_t telegrams_seen = decoder_.stats().telegrams;
  const uint64_t telegrams_at_send = telegrams_seen;
  const uint64_t discarded_at_send = decoder_.stats().bytes_discarded;
  for (;;)
  {
    // While probing rates, more garbage than a frame without one valid telegram means a
    // device streaming at another rate; any 06h in it would pass for an ACK, so give up.
    if (detecting_ && decoder_.stats().telegrams == telegrams_at_send &&
        decoder_.stats().bytes_discarded - discarded_at_send > kNoiseBytes)
      return Outcome::kTimeout;
    if (got_reply_)
      return Outcome::kOk;
    if (got_nak_)
      return Outcome::kNak;
    if (got_incorrect_)
      return Outcome::kRejected;
    const Clock::time_point now = Clock::now();
    if (now >= reply_deadline)
      return Outcome::kTimeout;
    if (!got_ack_ && now >= ack_deadline)
    {
      if (decoder_.stats().telegrams == telegrams_seen)
        return Outcome::kTimeout;  // no ACK: the request was lost or the rate is wrong
      telegrams_seen = decoder_.stats().telegrams;
      ack_deadline = now + toDuration(config_.ack_timeout + kMaxFrameBytes * byte_seconds_);
    }
    const Clock::time_point until = got_ack_ ? reply_deadline : std::min(reply_deadline, ack_deadline);
    Outcome r = readSome(std::max(0.001, secondsBetween(now, until)));
    if (r == Outcome::kDeviceLost || r == Outcome::kStopping)
      return r;
  }
}

LmsDriver::Outcome LmsDriver::request(const Frame& frame, uint8_t reply_code, double reply_timeout, Reply* reply,
                                      int tries)
{
  if (frame.size == 0)
    return Outcome::kRejected;
  Outcome r = Outcome::kTimeout;
  for (int i = 0; i < tries; ++i)
  {
    r = requestOnce(frame, reply_code, reply_timeout, reply);
    if (r == Outcome::kOk || r == Outcome::kRejected || r == Outcome::kDeviceLost || r == Outcome::kStopping)
      return r;
    // Timeouts while probing rates are expected; once the rate is known they are faults.
    if (r == Outcome::kTimeout && !detecting_)
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.timeouts;
    }
    // After a NAK the LMS wants >= 30 ms of silence before the retry.
    if (!sleepInterruptible(kNakPause))
      return Outcome::kStopping;
  }
  return r;
}

// ------------------------------------------------------------------ sequence

bool LmsDriver::probeAt(int baud)
{
  port_.setBaud(baud);
  byte_seconds_ = 10.0 / baud;
  port_.flushInput();
  decoder_.clear();
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  // Stop a stream left running at this rate so the status reply is not buried.
  Reply r;
  // A stray 06h in noise at a wrong rate looks like an ACK: keep the probe's reply wait short.
  Outcome o = request(makeStopContinuous(adr), kReplySwitchMode, config_.reply_timeout, &r, 1);
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    throw SerialError(o == Outcome::kStopping ? "stopping" : "device lost", EIO);
  o = request(makeStatusRequest(adr), kReplyStatus, config_.reply_timeout, &r, 2);
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    throw SerialError(o == Outcome::kStopping ? "stopping" : "device lost", EIO);
  if (o != Outcome::kOk)
    return false;
  StatusReply s;
  if (!decodeStatus(r.view(), &s))
    return false;
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.baud = baud;
  status_.software_version = s.software_version;
  status_.angle = s.scan_angle_deg;
  status_.resolution = s.resolution_centideg / 100.0;
  status_.units = s.units;
  status_.permanent_baud = s.permanent_baud;
  measuring_mode_ = s.measuring_mode;
  return true;
}

bool LmsDriver::detectBaud()
{
  struct Flag
  {
    bool& f;
    explicit Flag(bool& flag) : f(flag)
    {
      f = true;
    }
    ~Flag()
    {
      f = false;
    }
  } detecting(detecting_);
  std::vector<int> order{ config_.baud };
  for (int b : { 9600, 19200, 38400, 500000 })
    if (b != config_.baud)
      order.push_back(b);
  for (int b : order)
  {
    if (stop_)
      return false;
    if (probeAt(b))
      return true;
  }
  return false;
}

bool LmsDriver::switchBaud(int baud)
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  Reply r;
  // The A0h of a baud change still comes at the old rate.
  Outcome o = request(makeBaudSwitch(static_cast<uint32_t>(baud), adr), kReplySwitchMode, config_.mode_timeout, &r,
                      config_.retries);
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    return false;
  ModeSwitchReply m;
  if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
  {
    setError("device refused the switch to " + std::to_string(baud) + " Bd");
    return false;
  }
  port_.setBaud(baud);
  byte_seconds_ = 10.0 / baud;
  if (!sleepInterruptible(kBaudSettle))
    return false;
  port_.flushInput();
  decoder_.clear();
  return true;
}

bool LmsDriver::configure()
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  Reply r;
  auto fail = [this](const std::string& what, Outcome o) {
    if (o == Outcome::kDeviceLost)
      return false;
    if (o == Outcome::kTimeout)
      setError(what + ": timeout");
    else if (o == Outcome::kNak)
      setError(what + ": NAK");
    else if (o == Outcome::kRejected)
      setError(what + ": rejected");
    else if (o != Outcome::kStopping)
      setError(what + ": bad reply");
    return false;
  };

  int current_baud = 0;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    current_baud = status_.baud;
  }
  if (current_baud != config_.baud)
  {
    if (!switchBaud(config_.baud))
      return false;
  }

  // Status at the final rate doubles as the probe that the switch worked.
  Outcome o = request(makeStatusRequest(adr), kReplyStatus, config_.reply_timeout, &r, config_.retries);
  StatusReply st;
  if (o != Outcome::kOk || !decodeStatus(r.view(), &st))
    return fail("status (31h)", o);
  measuring_mode_ = st.measuring_mode;

  o = request(makeTypeRequest(adr), kReplyType, config_.reply_timeout, &r, config_.retries);
  std::string type;
  if (o != Outcome::kOk || !decodeTypeString(r.view(), &type))
    return fail("type (3Ah)", o);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.baud = config_.baud;
    status_.type = type;
    status_.software_version = st.software_version;
    status_.angle = st.scan_angle_deg;
    status_.resolution = st.resolution_centideg / 100.0;
    status_.units = st.units;
    status_.permanent_baud = st.permanent_baud;
  }

  const bool interlaced = usesInterlaced(config_.angle, config_.resolution);
  // Interlaced telegrams always span 180 deg at 1 deg whatever the variant, so the
  // variant only matters for complete scans.
  const uint16_t want_res = static_cast<uint16_t>(std::lround(config_.resolution * 100.0));
  if (!interlaced && (st.scan_angle_deg != config_.angle || st.resolution_centideg != want_res))
  {
    o = request(makeVariant(static_cast<uint16_t>(config_.angle), want_res, adr), kReplyVariant,
                config_.mode_timeout, &r, config_.retries);
    VariantReply v;
    if (o != Outcome::kOk || !decodeVariant(r.view(), &v))
      return fail("variant (3Bh)", o);
    if (!v.ok)
    {
      setError("variant (3Bh): device refused " + std::to_string(config_.angle) + " deg / " +
               std::to_string(want_res) + " centideg");
      return false;
    }
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.angle = v.angle_deg;
    status_.resolution = v.resolution_centideg / 100.0;
  }

  o = request(makeConfigRequest(adr), kReplyConfig, config_.reply_timeout, &r, config_.retries);
  ConfigBlock cfg;
  if (o != Outcome::kOk || !decodeConfig(r.view(), &cfg))
    return fail("configuration (74h)", o);
  measuring_mode_ = cfg.measuringMode();
  if (cfg.units() != config_.units)
  {
    // EEPROM write: only when the units really differ.
    o = request(makeInstallationMode(kDefaultPassword, adr), kReplySwitchMode, config_.mode_timeout, &r,
                config_.retries);
    ModeSwitchReply m;
    if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
      return fail("installation mode (20h 00h)", o == Outcome::kOk ? Outcome::kRejected : o);
    ConfigBlock want = cfg;
    want.setUnits(config_.units);
    o = request(makeConfigWrite(want, adr), kReplyWriteConfig, config_.config_timeout, &r, config_.retries);
    ConfigWriteReply w;
    const bool written = o == Outcome::kOk && decodeConfigWrite(r.view(), &w) && w.accepted;
    // Back to monitoring mode whatever happened, so the unit is not left blocked.
    Outcome back = request(makeStopContinuous(adr), kReplySwitchMode, config_.mode_timeout, &r, config_.retries);
    if (!written)
      return fail("configuration write (77h)", o == Outcome::kOk ? Outcome::kRejected : o);
    if (back != Outcome::kOk)
      return fail("monitoring mode (20h 25h)", back);
    measuring_mode_ = w.config.measuringMode();
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.units = w.config.units();
  }
  else
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.units = cfg.units();
  }

  assembler_.setResolution(config_.resolution);
  assembler_.reset();
  scan_first_byte_valid_ = false;
  const Frame start = interlaced ? makeStartPartialScans(adr) : makeStartContinuous(adr);
  streaming_ = true;  // B0h may follow the A0h immediately
  o = request(start, kReplySwitchMode, config_.mode_timeout, &r, config_.retries);
  ModeSwitchReply m;
  if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
  {
    streaming_ = false;
    return fail(interlaced ? "partial scans (20h 2Ah)" : "continuous output (20h 24h)",
                o == Outcome::kOk ? Outcome::kRejected : o);
  }
  return true;
}

void LmsDriver::stream()
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  const double expected = expectedRate(config_.angle, config_.resolution, config_.baud);
  const double stall = std::max(config_.stall_min, 5.0 / expected);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_scan_time_ = Clock::now();
  }
  int stalls = 0;
  uint64_t scans_at_stall = 0;
  const bool interlaced = usesInterlaced(config_.angle, config_.resolution);
  while (!stop_)
  {
    Outcome o = readSome(kReadSlice);
    if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
      return;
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
      return;
    }
    // First stall: the unit may have missed the mode change or dropped out of it; ask again.
    Reply r;
    o = request(interlaced ? makeStartPartialScans(adr) : makeStartContinuous(adr), kReplySwitchMode,
                config_.mode_timeout, &r, 1);
    if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
      return;
  }
}

}  // namespace sick_lms_driver
