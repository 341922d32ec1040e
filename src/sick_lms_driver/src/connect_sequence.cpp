/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/connect_sequence.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/scan_timing.h"

namespace sick_lms_driver
{
namespace
{
constexpr double kBaudSettle = 0.1;  // pause after switching the host UART [s]
}  // namespace

ConnectSequence::ConnectSequence(const LmsDriverConfig& config, LmsLink& link, StopSignal& stop,
                                 ConnectObserver& observer)
  : config_(config), link_(link), stop_(stop), observer_(observer), fallback_(config.baud, config.baud_attempts)
{
  facts_.target_baud = fallback_.target();
}

bool BaudFallback::switchFailed()
{
  ++total_failures_;
  if (++in_a_row_ < attempts_)
    return false;
  // The next lower LMS rate, if there is one.
  int lower = 0;
  for (int b : kLmsBauds)
    if (b < target_)
      lower = b;
  if (lower == 0)
    return false;
  target_ = lower;
  in_a_row_ = 0;
  return true;
}

Frame ConnectSequence::startFrame() const
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  return usesInterlaced(config_.angle, config_.resolution) ? makeStartPartialScans(adr) : makeStartContinuous(adr);
}

Outcome ConnectSequence::connect()
{
  link_.setAckTimeout(config_.ack_timeout);
  Outcome o = link_.open(config_.port, config_.baud);
  if (o != Outcome::kOk)
    return o;
  o = detectBaud();
  if (o != Outcome::kOk)
  {
    if (o != Outcome::kStopping && o != Outcome::kDeviceLost)
      observer_.onError("no reply from the device at any baud rate");
    return o;
  }
  observer_.onConfiguring();
  return configure();
}

void ConnectSequence::takeStatus(int baud, const StatusReply& s)
{
  facts_.baud = baud;
  facts_.target_baud = fallback_.target();
  facts_.baud_switch_failures = fallback_.failures();
  facts_.software_version = s.software_version;
  facts_.angle = s.scan_angle_deg;
  facts_.resolution = s.resolution_centideg / 100.0;
  facts_.units = s.units;
  facts_.permanent_baud = s.permanent_baud;
  measuring_mode_ = s.measuring_mode;
}

Outcome ConnectSequence::probeAt(int baud)
{
  Outcome o = link_.setBaud(baud);
  if (o != Outcome::kOk)
    return o;
  link_.flushInput();
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  ReplyFrame r;
  // Stop a stream left running at this rate so the status reply is not buried. A stray 06h
  // in noise at a wrong rate looks like an ACK: the probe's reply wait stays short.
  o = link_.request(makeStopContinuous(adr), kReplySwitchMode, config_.reply_timeout, &r, 1);
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    return o;
  o = link_.request(makeStatusRequest(adr), kReplyStatus, config_.reply_timeout, &r, 2);
  if (o != Outcome::kOk)
    return o;
  StatusReply s;
  if (!decodeStatus(r.view(), &s))
    return Outcome::kRejected;
  takeStatus(baud, s);
  observer_.onFacts(facts_);
  return Outcome::kOk;
}

Outcome ConnectSequence::detectBaud()
{
  link_.setProbing(true);
  std::vector<int> order{ fallback_.target() };
  for (int b : kLmsBauds)
    if (b != fallback_.target())
      order.push_back(b);
  Outcome result = Outcome::kTimeout;
  for (int b : order)
  {
    if (stop_.requested())
    {
      result = Outcome::kStopping;
      break;
    }
    const Outcome o = probeAt(b);
    // A silent or garbled rate just moves on to the next one.
    if (o == Outcome::kOk || o == Outcome::kDeviceLost || o == Outcome::kStopping)
    {
      result = o;
      break;
    }
  }
  link_.setProbing(false);
  return result;
}

Outcome ConnectSequence::switchBaud(int baud)
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  ReplyFrame r;
  // The A0h of a baud change still comes at the old rate.
  Outcome o = link_.request(makeBaudSwitch(static_cast<uint32_t>(baud), adr), kReplySwitchMode, config_.mode_timeout,
                            &r, config_.retries);
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    return o;
  ModeSwitchReply m;
  if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
  {
    observer_.onError("device refused the switch to " + std::to_string(baud) + " Bd");
    return o == Outcome::kOk ? Outcome::kRejected : o;
  }
  o = link_.setBaud(baud);
  if (o != Outcome::kOk)
    return o;
  if (!stop_.sleepFor(kBaudSettle))
    return Outcome::kStopping;
  link_.flushInput();
  return Outcome::kOk;
}

Outcome ConnectSequence::switchFailed(int baud, Outcome o)
{
  if (fallback_.switchFailed())
    observer_.onError("switch to " + std::to_string(baud) + " Bd failed " + std::to_string(config_.baud_attempts) +
                      " times: falling back to " + std::to_string(fallback_.target()) + " Bd");
  facts_.target_baud = fallback_.target();
  facts_.baud_switch_failures = fallback_.failures();
  observer_.onFacts(facts_);
  return o;
}

Outcome ConnectSequence::fail(const std::string& what, Outcome o)
{
  if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
    return o;
  if (o == Outcome::kTimeout)
    observer_.onError(what + ": timeout");
  else if (o == Outcome::kNak)
    observer_.onError(what + ": NAK");
  else if (o == Outcome::kRejected)
    observer_.onError(what + ": rejected");
  else
    observer_.onError(what + ": bad reply");
  // A reply that arrived but says nothing usable is a refusal.
  return o == Outcome::kOk ? Outcome::kRejected : o;
}

Outcome ConnectSequence::configure()
{
  const uint8_t adr = static_cast<uint8_t>(config_.address);
  ReplyFrame r;
  Outcome o = Outcome::kOk;
  const int target = fallback_.target();
  const bool switching = facts_.baud != target;
  if (switching)
  {
    o = switchBaud(target);
    if (o == Outcome::kDeviceLost || o == Outcome::kStopping)
      return o;
    if (o != Outcome::kOk)
      return switchFailed(target, o);
  }

  // Status at the final rate doubles as the probe that the switch worked.
  o = link_.request(makeStatusRequest(adr), kReplyStatus, config_.reply_timeout, &r, config_.retries);
  StatusReply st;
  if (o != Outcome::kOk || !decodeStatus(r.view(), &st))
  {
    // Silent at the new rate: an adapter that cannot run it counts as a failed switch.
    if (switching && o != Outcome::kDeviceLost && o != Outcome::kStopping)
      return switchFailed(target, fail("status (31h) at " + std::to_string(target) + " Bd", o));
    return fail("status (31h)", o);
  }
  if (switching)
    fallback_.switchOk();

  o = link_.request(makeTypeRequest(adr), kReplyType, config_.reply_timeout, &r, config_.retries);
  std::string type;
  if (o != Outcome::kOk || !decodeTypeString(r.view(), &type))
    return fail("type (3Ah)", o);
  facts_.type = type;
  takeStatus(target, st);
  observer_.onFacts(facts_);

  const bool interlaced = usesInterlaced(config_.angle, config_.resolution);
  // Interlaced telegrams always span 180 deg at 1 deg whatever the variant, so the
  // variant only matters for complete scans.
  const uint16_t want_res = static_cast<uint16_t>(std::lround(config_.resolution * 100.0));
  if (!interlaced && (st.scan_angle_deg != config_.angle || st.resolution_centideg != want_res))
  {
    o = link_.request(makeVariant(static_cast<uint16_t>(config_.angle), want_res, adr), kReplyVariant,
                      config_.mode_timeout, &r, config_.retries);
    VariantReply v;
    if (o != Outcome::kOk || !decodeVariant(r.view(), &v))
      return fail("variant (3Bh)", o);
    if (!v.ok)
    {
      observer_.onError("variant (3Bh): device refused " + std::to_string(config_.angle) + " deg / " +
                        std::to_string(want_res) + " centideg");
      return Outcome::kRejected;
    }
    facts_.angle = v.angle_deg;
    facts_.resolution = v.resolution_centideg / 100.0;
    observer_.onFacts(facts_);
  }

  o = link_.request(makeConfigRequest(adr), kReplyConfig, config_.reply_timeout, &r, config_.retries);
  ConfigBlock cfg;
  if (o != Outcome::kOk || !decodeConfig(r.view(), &cfg))
    return fail("configuration (74h)", o);
  measuring_mode_ = cfg.measuringMode();
  if (cfg.units() != config_.units)
  {
    // EEPROM write: only when the units really differ.
    o = link_.request(makeInstallationMode(kDefaultPassword, adr), kReplySwitchMode, config_.mode_timeout, &r,
                      config_.retries);
    ModeSwitchReply m;
    if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
      return fail("installation mode (20h 00h)", o == Outcome::kOk ? Outcome::kRejected : o);
    ConfigBlock want = cfg;
    want.setUnits(config_.units);
    o = link_.request(makeConfigWrite(want, adr), kReplyWriteConfig, config_.config_timeout, &r, config_.retries);
    ConfigWriteReply w;
    const bool written = o == Outcome::kOk && decodeConfigWrite(r.view(), &w) && w.accepted;
    // Back to monitoring mode whatever happened, so the unit is not left blocked.
    const Outcome back =
        link_.request(makeStopContinuous(adr), kReplySwitchMode, config_.mode_timeout, &r, config_.retries);
    if (!written)
      return fail("configuration write (77h)", o == Outcome::kOk ? Outcome::kRejected : o);
    if (back != Outcome::kOk)
      return fail("monitoring mode (20h 25h)", back);
    measuring_mode_ = w.config.measuringMode();
    facts_.units = w.config.units();
  }
  else
  {
    facts_.units = cfg.units();
  }
  observer_.onFacts(facts_);

  observer_.onStreamStart(true, measuring_mode_);
  o = link_.request(startFrame(), kReplySwitchMode, config_.mode_timeout, &r, config_.retries);
  ModeSwitchReply m;
  if (o != Outcome::kOk || !decodeModeSwitch(r.view(), &m) || !m.ok())
  {
    observer_.onStreamStart(false, measuring_mode_);
    return fail(interlaced ? "partial scans (20h 2Ah)" : "continuous output (20h 24h)",
                o == Outcome::kOk ? Outcome::kRejected : o);
  }
  return Outcome::kOk;
}

double Backoff::next(bool streamed)
{
  if (streamed)
    next_ = min_;
  const double pause = next_;
  next_ = std::min(next_ * 2.0, max_);
  return pause;
}

}  // namespace sick_lms_driver
