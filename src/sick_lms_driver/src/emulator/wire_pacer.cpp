/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/wire_pacer.h"

#include <algorithm>

#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{
namespace
{
constexpr double kWriteSlice = 0.002;  // wire time written per write() call [s]
constexpr double kIdlePoll = 0.02;     // longest sleep of the device loop [s]
constexpr double kCatchUp = 0.15;      // wire time a late loop may catch up in one burst [s]
constexpr double kRetry = 0.001;       // retry of a write the pty refused [s]
constexpr std::size_t kSpareSegments = 16;
}  // namespace

WirePacer::WirePacer(const EmulatorOptions& options, std::mt19937& rng, EmulatorCounters& counters,
                     WireListener& listener)
  : opt_(options), rng_(rng), counters_(counters), listener_(listener)
{
}

void WirePacer::clear(double now)
{
  while (!out_.empty())
  {
    recycle(std::move(out_.front()));
    out_.pop_front();
  }
  unwritten_.clear();
  tx_free_at_ = now;
}

WirePacer::Segment WirePacer::newSegment()
{
  if (spare_.empty())
    return Segment();
  Segment s = std::move(spare_.back());
  spare_.pop_back();
  s.bytes.clear();
  s.offset = 0;
  s.stream = false;
  s.baud_after = 0;
  s.power_on_after = false;
  return s;
}

void WirePacer::recycle(Segment&& s)
{
  if (spare_.size() < kSpareSegments)
    spare_.push_back(std::move(s));
}

void WirePacer::enqueue(const uint8_t* bytes, std::size_t n, bool stream_data, double now, uint32_t baud_after,
                        bool power_on_after)
{
  // An answer on an idle line starts now; stream data keeps the device's own timeline.
  if (out_.empty() && !stream_data)
    tx_free_at_ = std::max(tx_free_at_, now);
  Segment s = newSegment();
  s.bytes.assign(bytes, bytes + n);
  s.stream = stream_data;
  s.baud_after = baud_after;
  s.power_on_after = power_on_after;
  out_.push_back(std::move(s));
}

void WirePacer::dropUnsentStream()
{
  for (auto it = out_.begin(); it != out_.end();)
  {
    if (it->stream && it->offset == 0)
    {
      recycle(std::move(*it));
      it = out_.erase(it);
    }
    else
      ++it;
  }
}

std::size_t WirePacer::garbleIncoming(uint8_t* bytes, std::size_t n, uint32_t host_baud)
{
  if (host_baud == listener_.deviceBaud())
    return n;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (rng_() & 1u)
      bytes[k++] = static_cast<uint8_t>(rng_());
  counters_.update([n](EmulatorStats& s) { s.mismatched_bytes += n; });
  return k;
}

double WirePacer::pump(double now, WireEnd& end)
{
  // Bytes already "on the wire" that a full pty buffer did not take yet: they are
  // delivered late rather than lost, so a host stalled by the scheduler does not see
  // truncated telegrams.
  if (!unwritten_.empty())
  {
    const std::size_t w = end.write(unwritten_.data(), unwritten_.size());
    unwritten_.erase(unwritten_.begin(), unwritten_.begin() + static_cast<std::ptrdiff_t>(w));
    if (!unwritten_.empty())
      return now + kRetry;
  }
  while (!out_.empty())
  {
    const uint32_t baud = listener_.deviceBaud();
    const double byte_time = byteTime(baud);
    if (tx_free_at_ > now + kRetry)
      return tx_free_at_ - kRetry;
    const double base = std::max(tx_free_at_, now - kCatchUp);
    std::size_t budget = static_cast<std::size_t>((now + kWriteSlice - base) / byte_time);
    budget = std::max<std::size_t>(budget, 1);
    Segment& seg = out_.front();
    const std::size_t n = std::min(budget, seg.bytes.size() - seg.offset);
    const bool mismatch = end.hostBaud() != baud;
    uint8_t buf[kMaxFrameBytes];
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      uint8_t b = seg.bytes[seg.offset + i];
      if (opt_.drop_bytes > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < opt_.drop_bytes)
      {
        counters_.update([](EmulatorStats& s) { ++s.bytes_dropped; });
        continue;
      }
      if (mismatch)
      {
        // A receiver at the wrong rate loses about half the bytes (framing errors)
        // and samples the rest into different values.
        if (rng_() & 1u)
          continue;
        b = static_cast<uint8_t>(rng_());
      }
      buf[k++] = b;
    }
    // The device switches rate as the last byte of an A0h answer leaves: publish the new
    // rate before that byte can reach the host, so that a host that has read the answer
    // never sees the old rate.
    if (seg.offset + n >= seg.bytes.size() && seg.baud_after != 0)
      listener_.switchBaud(seg.baud_after);
    if (k > 0)
    {
      const std::size_t done = end.write(buf, k);
      if (done < k)
        unwritten_.assign(buf + done, buf + k);
    }
    seg.offset += n;
    tx_free_at_ = base + n * byte_time;
    if (seg.offset >= seg.bytes.size())
    {
      const uint32_t next_baud = seg.baud_after;
      const bool power_on = seg.power_on_after;
      recycle(std::move(out_.front()));
      out_.pop_front();
      if (next_baud != 0)
        tx_free_at_ = std::max(tx_free_at_, now);
      if (power_on)
        listener_.powerOnAfter(now);
    }
    if (!unwritten_.empty())
      return now + kRetry;
  }
  return now + kIdlePoll;
}

}  // namespace sick_lms_driver
