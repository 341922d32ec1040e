/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/emulator_device.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/scan_timing.h"

namespace sick_lms_driver
{
namespace
{
// B1h data block (offsets 1..152) of a real unit; the emulator patches the
// fields that reflect its state (mode, variant, baud, units, ...).
const uint8_t kStatusTemplate[kStatusDataSize] = {
  0x56, 0x30, 0x32, 0x2e, 0x31, 0x39, 0x20, 0x25, 0x00, 0x30, 0x35, 0x32, 0x37, 0x30, 0x34, 0x39, 0x37, 0x00, 0x92,
  0x01, 0x00, 0x00, 0x1a, 0x01, 0x00, 0x00, 0xdf, 0x01, 0x00, 0x00, 0x9b, 0x02, 0x00, 0x00, 0x77, 0x01, 0x11, 0x01,
  0xc1, 0x01, 0x46, 0x01, 0xb0, 0x01, 0x52, 0x02, 0x67, 0x01, 0xee, 0x01, 0xd8, 0x01, 0xd8, 0x01, 0x94, 0x02, 0x8b,
  0x03, 0x65, 0x01, 0x65, 0x01, 0xb2, 0x01, 0xb2, 0x01, 0x94, 0x00, 0x01, 0x00, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00,
  0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0xa1, 0x00, 0x25, 0x01, 0x0c, 0x0b, 0x26, 0x01, 0x80, 0x0a, 0x99, 0x03, 0x99,
  0x03, 0x99, 0x03, 0x99, 0x03, 0x08, 0x04, 0x00, 0x03, 0x00, 0x02, 0xb4, 0x00, 0x32, 0x00, 0x02, 0x00, 0x00, 0x00,
  0x01, 0x19, 0x80, 0x02, 0x00, 0x00, 0x01, 0x01, 0x01, 0x56, 0x30, 0x32, 0x2e, 0x30, 0x32, 0x20, 0x0b, 0x9e, 0x07,
  0x00, 0xe3, 0xc4, 0x1e, 0x00, 0x54, 0xa3, 0x07, 0x00, 0x35, 0xcc, 0x1e, 0x00, 0x52, 0x06, 0x8e, 0x06, 0x58, 0x02
};

// F4h block of an LMS291 with factory settings: no blanking, stop threshold
// 0x46 / standard sensitivity, no real-time indices, measuring mode 00h
// (80 m, fields A/B + dazzle), cm units, dazzle evaluation 2.
ConfigBlock factoryConfig()
{
  ConfigBlock c;
  c.raw.fill(0);
  c.raw[2] = 0x46;
  c.raw[32] = 0x02;
  return c;
}

constexpr double kResetDuration = 0.5;  // 91h -> 90h [s]
constexpr double kIdlePoll = 0.02;      // longest sleep of the device loop [s]
constexpr double kCatchUp = 0.15;       // line time a late loop may catch up in one burst [s]
constexpr double kBusyPoll = 0.0005;    // recheck of a busy line [s]
constexpr uint8_t kStatusOk = 0x10;
constexpr uint32_t kPowerOnBaud = 9600;
}  // namespace

DeviceModel::DeviceModel(const EmulatorOptions& options, EmulatorCounters& counters)
  : opt_(options)
  , counters_(counters)
  , rng_(options.seed)
  , pacer_(opt_, rng_, counters_, *this)
  , decoder_(DecoderRole::kDevice, options.address)
  , baud_(options.baud)
  , source_(std::make_shared<OrchardScene>())
  , operating_mode_(kModeOnRequest)
  , config_(factoryConfig())
{
  garbage_.reserve(64);
  setStatusFlags(options.status_flags);
}

uint8_t DeviceModel::statusByte() { return kStatusOk; }

uint8_t DeviceModel::operatingMode() const
{
  return installation_ ? static_cast<uint8_t>(kModeInstallation) : operating_mode_;
}

void DeviceModel::start(double now)
{
  t_start_ = now;
  pacer_.clear(now);
  if (opt_.send_power_on)
    sendPowerOn(now);
}

void DeviceModel::lineReset(double now)
{
  decoder_.clear();
  pacer_.clear(now);
}

void DeviceModel::setRangeSource(std::shared_ptr<RangeSource> source)
{
  std::lock_guard<std::mutex> lock(source_mutex_);
  source_ = source ? std::move(source) : std::make_shared<OrchardScene>();
}

void DeviceModel::requestUnplug(double seconds) { unplug_request_.store(std::max(0.0, seconds)); }

double DeviceModel::takeUnplug(double now)
{
  const double req = unplug_request_.exchange(-1.0);
  if (req >= 0.0)
    return req;
  if (!auto_unplug_done_ && opt_.unplug_at >= 0.0 && now - t_start_ >= opt_.unplug_at)
  {
    auto_unplug_done_ = true;
    return opt_.unplug_for;
  }
  return -1.0;
}

double DeviceModel::nextUnplugAt() const
{
  if (opt_.unplug_at >= 0.0 && !auto_unplug_done_)
    return t_start_ + opt_.unplug_at;
  return std::numeric_limits<double>::infinity();
}

// ------------------------------------------------------------ output

void DeviceModel::reply(const std::vector<uint8_t>& payload, double now, uint32_t baud_after, bool power_on_after)
{
  const Frame f = encodeReply(opt_.address, payload.data(), payload.size(), currentStatus());
  pacer_.enqueue(f.data(), f.size, false, now, baud_after, power_on_after);
}

void DeviceModel::incorrect(double now)
{
  reply({ kReplyIncorrect }, now);
  counters_.update([](EmulatorStats& s) { ++s.incorrect; });
}

void DeviceModel::replyBlock(uint8_t code, const uint8_t* data, std::size_t n, double now)
{
  std::vector<uint8_t> p(1 + n);
  p[0] = code;
  std::copy(data, data + n, p.begin() + 1);
  reply(p, now);
}

void DeviceModel::sendPowerOn(double now)
{
  replyBlock(kReplyPowerOn, reinterpret_cast<const uint8_t*>(opt_.type.data()), opt_.type.size(), now);
}

void DeviceModel::powerOnAfter(double now) { power_on_at_ = now + kResetDuration; }

// ------------------------------------------------------------ scans

int DeviceModel::rotationsPerStreamedScan() const
{
  if (stream_ == StreamMode::kPartial)
    return 1;
  return rotationsPerScan(resolution_centideg_ / 100.0);
}

uint64_t DeviceModel::completedRotations(double now) const
{
  return static_cast<uint64_t>(std::floor((now - t_start_) / kRotationPeriod));
}

Frame DeviceModel::buildScan(bool partial, uint64_t rotation)
{
  float ranges[kMaxValuesPerTelegram];
  std::size_t n = 0;
  double angle_min = 0.0, inc = 0.0;
  uint8_t raster = 0;
  if (partial)
  {
    raster = static_cast<uint8_t>(rotation % 4);
    n = raster == 0 ? 181 : 180;
    angle_min = (-90.0 + 0.25 * raster) * M_PI / 180.0;
    inc = M_PI / 180.0;
  }
  else
  {
    const double res = resolution_centideg_ / 100.0;
    n = static_cast<std::size_t>(valuesPerScan(angle_deg_, res));
    angle_min = -0.5 * angle_deg_ * M_PI / 180.0;
    inc = res * M_PI / 180.0;
  }
  {
    std::shared_ptr<RangeSource> src;
    {
      std::lock_guard<std::mutex> lock(source_mutex_);
      src = source_;
    }
    src->fill(angle_min, inc, n, ranges);
  }
  const int bits = rangeBitsForMode(config_.measuringMode());
  const Units units = config_.units();
  uint16_t words[kMaxValuesPerTelegram];
  for (std::size_t i = 0; i < n; ++i)
    words[i] = metresToRange(ranges[i], bits, units);
  uint8_t idx[2] = { static_cast<uint8_t>(rotation & 0xFF), telegram_index_ };
  const bool indices = config_.realTimeIndices();
  ++telegram_index_;
  return encodeScan(opt_.address, words, n, units, partial, raster, indices ? idx : nullptr, currentStatus());
}

void DeviceModel::enqueueScanTelegram(bool partial, uint64_t rotation, double now)
{
  Frame f = buildScan(partial, rotation);
  ++scans_built_;
  if (opt_.garbage_every > 0 && scans_built_ % opt_.garbage_every == 0)
  {
    garbage_.clear();
    const int len = 8 + static_cast<int>(rng_() % 33);
    for (int i = 0; i < len; ++i)
    {
      const uint32_t r = rng_() % 8;
      garbage_.push_back(r == 0 ? kStx : r == 1 ? 0x80 : r == 2 ? kAck : r == 3 ? kNak : static_cast<uint8_t>(rng_()));
    }
    pacer_.enqueue(garbage_.data(), garbage_.size(), true, now);
    counters_.update([](EmulatorStats& s) { ++s.garbage_bursts; });
  }
  const bool corrupt = opt_.corrupt_every > 0 && scans_built_ % opt_.corrupt_every == 0;
  if (corrupt)
    f.bytes[f.size - 2] ^= 0x5A;
  pacer_.enqueue(f.data(), f.size, true, now);
  counters_.update(
      [corrupt](EmulatorStats& s)
      {
        ++s.scans_sent;
        if (corrupt)
          ++s.scans_corrupted;
      });
}

void DeviceModel::startStream(StreamMode m, double now)
{
  stream_ = m;
  const uint64_t r = static_cast<uint64_t>(rotationsPerStreamedScan());
  last_sent_rotation_ = (completedRotations(now) / r) * r;
}

// Streams scans on the device's own timeline: scan k goes out when it is complete and
// the line is free, and then the newest complete scan is the one sent. Decisions use
// emulated line time, not the moment the caller woke up, so scheduling jitter does not
// change the rate or skip rotations.
double DeviceModel::streamTick(double now)
{
  if (stream_ == StreamMode::kOff || installation_)
    return now + kIdlePoll;
  if (!pacer_.idle())
    return std::max(now + kBusyPoll, pacer_.lineFreeAt());
  const uint64_t r = static_cast<uint64_t>(rotationsPerStreamedScan());
  const double next_complete = t_start_ + static_cast<double>(last_sent_rotation_ + r) * kRotationPeriod;
  double line = std::max(pacer_.lineFreeAt(), next_complete);
  if (line > now)
    return line;
  line = std::max(line, now - kCatchUp);
  const uint64_t pick = std::max<uint64_t>(last_sent_rotation_ + r, (completedRotations(line) / r) * r);
  last_sent_rotation_ = pick;
  pacer_.setLineFreeAt(line);
  enqueueScanTelegram(stream_ == StreamMode::kPartial, pick, now);
  return now;
}

double DeviceModel::tick(double now)
{
  if (power_on_at_ >= 0.0 && now >= power_on_at_)
  {
    power_on_at_ = -1.0;
    if (!permanent_baud_)
      baud_.store(kPowerOnBaud);
    sendPowerOn(now);
  }
  double wake = streamTick(now);
  if (power_on_at_ >= 0.0)
    wake = std::min(wake, power_on_at_);
  return wake;
}

// ------------------------------------------------------------ requests

void DeviceModel::receive(const uint8_t* bytes, std::size_t n, uint32_t host_baud, double now)
{
  uint8_t buf[1024];
  while (n > 0)
  {
    std::size_t k = std::min(n, sizeof(buf));
    std::memcpy(buf, bytes, k);
    bytes += k;
    n -= k;
    // Host and device disagree on the rate: what arrives is noise.
    k = pacer_.garbleIncoming(buf, k, host_baud);
    decoder_.feedAll(buf, k,
                     [&](DecodeEvent ev, const TelegramView& t)
                     {
                       if (ev == DecodeEvent::kTelegram)
                       {
                         handleRequest(t, now);
                       }
                       else if (ev == DecodeEvent::kCrcError)
                       {
                         pacer_.dropUnsentStream();
                         const uint8_t nak = kNak;
                         pacer_.enqueue(&nak, 1, false, now);
                         counters_.update([](EmulatorStats& s) { ++s.naks; });
                       }
                     });
  }
}

std::vector<uint8_t> DeviceModel::statusBlock() const
{
  std::vector<uint8_t> p(1 + kStatusDataSize);
  p[0] = kReplyStatus;
  std::memcpy(p.data() + 1, kStatusTemplate, kStatusDataSize);
  uint8_t* s = p.data();  // offsets from the B1h byte
  const std::size_t v = opt_.type.rfind(';');
  std::string version = v == std::string::npos ? "V02.10 " : opt_.type.substr(v + 1);
  version.resize(7, ' ');
  std::memcpy(s + 1, version.data(), 7);
  s[8] = operatingMode();
  s[9] = 0;
  const char serial[] = "LMS291EM";
  std::memcpy(s + 10, serial, 8);
  s[102] = config_.measuringMode();
  s[107] = angle_deg_ & 0xFF;
  s[108] = angle_deg_ >> 8;
  s[109] = resolution_centideg_ & 0xFF;
  s[110] = resolution_centideg_ >> 8;
  const uint16_t code = baudToBaudCode(baud_.load());
  s[116] = code & 0xFF;
  s[117] = code >> 8;
  s[119] = permanent_baud_ ? 1 : 0;
  s[120] = opt_.address;
  s[122] = static_cast<uint8_t>(config_.units());
  s[123] = 1;
  return p;
}

void DeviceModel::handleSwitchMode(const TelegramView& t, double now)
{
  const uint8_t* d = t.data();
  const std::size_t n = t.dataSize();
  if (n < 1)
    return incorrect(now);
  const uint8_t sub = d[0];
  if (sub == kModeInstallation || sub == kModeTestPassword)
  {
    if (n != 9)
      return incorrect(now);
    const bool ok = std::memcmp(d + 1, kDefaultPassword, 8) == 0;
    if (ok && sub == kModeInstallation)
    {
      installation_ = true;
      stream_ = StreamMode::kOff;
    }
    return reply({ kReplySwitchMode, static_cast<uint8_t>(ok ? 0x00 : 0x01) }, now);
  }
  if (n != 1)
    return incorrect(now);
  if (const uint32_t baud = modeToBaud(sub))
  {
    // --refuse-baud: "not possible", the unit stays at its rate.
    if (baud == opt_.refuse_baud)
      return reply({ kReplySwitchMode, 0x02 }, now);
    // The answer goes out at the old rate; the switch follows it.
    reply({ kReplySwitchMode, 0x00 }, now, baud);
    counters_.update([](EmulatorStats& s) { ++s.baud_switches; });
    return;
  }
  switch (sub)
  {
    case kModeContinuous:
    case kModePartialScans:
      installation_ = false;
      operating_mode_ = sub;
      reply({ kReplySwitchMode, 0x00 }, now);
      startStream(sub == kModeContinuous ? StreamMode::kFull : StreamMode::kPartial, now);
      return;
    case kModeOnRequest:
    case kModeDiagnostic:
      installation_ = false;
      operating_mode_ = sub;
      stream_ = StreamMode::kOff;
      return reply({ kReplySwitchMode, 0x00 }, now);
    default: return incorrect(now);
  }
}

void DeviceModel::handleRequest(const TelegramView& t, double now)
{
  counters_.update([](EmulatorStats& s) { ++s.requests; });
  pacer_.dropUnsentStream();
  const uint8_t ack = kAck;
  pacer_.enqueue(&ack, 1, false, now);
  const uint8_t* d = t.data();
  const std::size_t n = t.dataSize();
  switch (t.command())
  {
    case kCmdReset:
      if (n != 0)
        return incorrect(now);
      stream_ = StreamMode::kOff;
      installation_ = false;
      operating_mode_ = kModeOnRequest;
      return reply({ kReplyResetAck }, now, 0, true);
    case kCmdSwitchMode: return handleSwitchMode(t, now);
    case kCmdRequestValues:
      if (n != 1 || (d[0] != kValuesFullScan && d[0] != kValuesInterlaced) || installation_)
        return incorrect(now);
      {
        const Frame f = buildScan(d[0] == kValuesInterlaced, completedRotations(now));
        pacer_.enqueue(f.data(), f.size, false, now);
      }
      return;
    case kCmdStatus:
      if (n != 0)
        return incorrect(now);
      return reply(statusBlock(), now);
    case kCmdErrorLog:
      if (n != 0)
        return incorrect(now);
      // Two entries that are no longer relevant, as a unit after a service.
      return reply({ kReplyErrorLog, 0x84, 0x16, 0x84, 0x31 }, now);
    case kCmdType:
      if (n != 0)
        return incorrect(now);
      return replyBlock(kReplyType, reinterpret_cast<const uint8_t*>(opt_.type.data()), opt_.type.size(), now);
    case kCmdVariant:
    {
      if (n != 4)
        return incorrect(now);
      const uint16_t a = static_cast<uint16_t>(d[0] | (d[1] << 8));
      const uint16_t r = static_cast<uint16_t>(d[2] | (d[3] << 8));
      const bool ok = makeVariant(a, r).size != 0;
      if (ok)
      {
        angle_deg_ = a;
        resolution_centideg_ = r;
        // The unit stops streaming when its variant changes mid-stream.
        stream_ = StreamMode::kOff;
        if (operating_mode_ == kModeContinuous || operating_mode_ == kModePartialScans)
          operating_mode_ = kModeOnRequest;
      }
      return reply({ kReplyVariant, static_cast<uint8_t>(ok ? 1 : 0), static_cast<uint8_t>(angle_deg_ & 0xFF),
                     static_cast<uint8_t>(angle_deg_ >> 8), static_cast<uint8_t>(resolution_centideg_ & 0xFF),
                     static_cast<uint8_t>(resolution_centideg_ >> 8) },
                   now);
    }
    case kCmdPermanentBaud:
      if (n != 1 || d[0] > 1)
        return incorrect(now);
      permanent_baud_ = d[0] == 1;
      return reply({ kReplyPermanentBaud, 0x01 }, now);
    case kCmdReadConfig:
      if (n != 0)
        return incorrect(now);
      return replyBlock(kReplyConfig, config_.raw.data(), config_.raw.size(), now);
    case kCmdWriteConfig:
    {
      if (n != kConfigSize)
        return incorrect(now);
      ConfigBlock c;
      std::copy(d, d + kConfigSize, c.raw.begin());
      const bool valid_mode = c.measuringMode() <= 0x06 || c.measuringMode() == 0x0F;
      const bool accept = installation_ && valid_mode && c.raw[6] <= 1;
      if (accept)
        config_ = c;
      std::vector<uint8_t> p{ kReplyWriteConfig, static_cast<uint8_t>(accept ? 1 : 0) };
      p.insert(p.end(), config_.raw.begin(), config_.raw.end());
      return reply(p, now);
    }
    default: return incorrect(now);
  }
}

}  // namespace sick_lms_driver
