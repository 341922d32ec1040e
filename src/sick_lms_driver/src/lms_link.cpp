/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/lms_link.h"

#include <algorithm>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/replies.h"

namespace sick_lms_driver
{
namespace
{
using Clock = LmsLink::Clock;

double secondsBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

Clock::duration toDuration(double s)
{
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

constexpr double kNakPause = 0.04;     // listing: wait >= 30 ms after a NAK
constexpr double kWriteTimeout = 0.2;  // a request is <= 16 bytes: 17 ms at 9600 Bd
constexpr double kReadSlice = 0.1;     // longest single wait, so stop() is prompt
constexpr double kQuiesceWait = 0.05;  // wait for the answer to the final 20h 25h
constexpr std::size_t kReadChunk = 4096;
// Garbage that marks a wrong rate while probing: more than the tail of one frame (a port
// opened mid-telegram at the right rate discards up to a frame before it syncs).
constexpr uint64_t kNoiseBytes = kMaxFrameBytes + 64;
}  // namespace

const char* toString(Outcome outcome)
{
  static const char* const kNames[] = { "ok", "timeout", "NAK", "rejected", "device lost", "stopping" };
  const auto i = static_cast<std::size_t>(outcome);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

void StopSignal::request()
{
  stop_ = true;
  {
    // Taking the lock orders the flag before a sleeper's predicate check.
    std::lock_guard<std::mutex> lock(mutex_);
  }
  wake_.notify_all();
}

bool StopSignal::sleepFor(double seconds)
{
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, toDuration(seconds), [this] { return stop_.load(); });
  return !stop_;
}

LmsLink::LmsLink(uint8_t address, StopSignal& stop, LinkListener& listener)
  : address_(address), stop_(stop), listener_(listener), decoder_(DecoderRole::kHost, address), rx_(kReadChunk)
{
}

Outcome LmsLink::open(const std::string& path, int baud)
{
  path_ = path;
  try
  {
    port_.open(path, baud);
  }
  catch (const SerialError& e)
  {
    listener_.onError(e.what());
    return Outcome::kDeviceLost;
  }
  arrival_.setByteSeconds(byteTime(baud));
  decoder_.clear();
  return Outcome::kOk;
}

void LmsLink::close() { port_.close(); }

Outcome LmsLink::setBaud(int baud)
{
  try
  {
    port_.setBaud(baud);
  }
  catch (const SerialError& e)
  {
    listener_.onError(e.what());
    return Outcome::kDeviceLost;
  }
  arrival_.setByteSeconds(byteTime(baud));
  return Outcome::kOk;
}

void LmsLink::flushInput()
{
  port_.flushInput();
  decoder_.clear();
}

Outcome LmsLink::readSome(double timeout_s)
{
  if (stop_.requested())
    return Outcome::kStopping;
  std::size_t n = 0;
  const IoStatus st = port_.read(rx_.data(), rx_.size(), std::min(timeout_s, kReadSlice), &n);
  if (st == IoStatus::kDeviceLost)
  {
    listener_.onError("device lost (EIO/EOF/hang-up on " + path_ + ")");
    return Outcome::kDeviceLost;
  }
  if (st == IoStatus::kTimeout)
    return Outcome::kTimeout;
  const uint64_t start = arrival_.addChunk(n, Clock::now());
  const uint8_t* p = rx_.data();
  std::size_t consumed = 0;
  for (;;)
  {
    // Call until kNone even with nothing left: a resync can leave a whole frame buffered.
    std::size_t used = 0;
    const DecodeEvent ev = decoder_.feed(p + consumed, n - consumed, &used);
    consumed += used;
    if (ev == DecodeEvent::kNone)
      break;
    // The byte that completed the event is the last one consumed.
    if (ev == DecodeEvent::kAck)
      got_ack_ = true;
    else if (ev == DecodeEvent::kNak)
      got_nak_ = true;
    else if (ev == DecodeEvent::kTelegram)
      dispatch(decoder_.telegram(), start + consumed - (start + consumed > 0 ? 1 : 0));
  }
  listener_.onDecoderStats(decoder_.stats());
  return Outcome::kOk;
}

void LmsLink::dispatch(const TelegramView& t, uint64_t last_offset)
{
  listener_.onStatusByte(t.status());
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
  listener_.onTelegram(t, arrival_.firstByteOf(last_offset, t.size()));
}

void LmsLink::endRequest()
{
  wanted_reply_ = 0;
  reply_out_ = nullptr;
  decoder_.setRequestPending(false);
}

Outcome LmsLink::requestOnce(const Frame& frame, uint8_t reply_code, double reply_timeout, ReplyFrame* reply)
{
  got_ack_ = got_nak_ = got_reply_ = got_incorrect_ = false;
  wanted_reply_ = reply_code;
  reply_out_ = reply;
  decoder_.setRequestPending(true);
  struct EndRequest
  {
    LmsLink* link;
    ~EndRequest() { link->endRequest(); }
  } end{ this };

  const IoStatus w = port_.write(frame.data(), frame.size, kWriteTimeout);
  if (w == IoStatus::kDeviceLost)
  {
    listener_.onError("device lost (write failed on " + path_ + ")");
    return Outcome::kDeviceLost;
  }
  if (w == IoStatus::kTimeout)
    return Outcome::kTimeout;
  const double byte_s = arrival_.byteSeconds();
  const Clock::time_point sent = Clock::now();
  // Our own frame is still on the wire for size * byte time.
  Clock::time_point ack_deadline = sent + toDuration(ack_timeout_ + frame.size * byte_s);
  const Clock::time_point reply_deadline = sent + toDuration(reply_timeout + frame.size * byte_s);
  // Valid telegrams mean the device talks at our rate and may be finishing a frame (a B0h
  // while streaming) before it ACKs; garbage at a wrong rate must not hold the window open.
  uint64_t telegrams_seen = decoder_.stats().telegrams;
  const uint64_t telegrams_at_send = telegrams_seen;
  const uint64_t discarded_at_send = decoder_.stats().bytes_discarded;
  for (;;)
  {
    if (probing_ && decoder_.stats().telegrams == telegrams_at_send &&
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
      ack_deadline = now + toDuration(ack_timeout_ + kMaxFrameBytes * byte_s);
    }
    const Clock::time_point until = got_ack_ ? reply_deadline : std::min(reply_deadline, ack_deadline);
    const Outcome r = readSome(std::max(0.001, secondsBetween(now, until)));
    if (r == Outcome::kDeviceLost || r == Outcome::kStopping)
      return r;
  }
}

Outcome LmsLink::request(const Frame& frame, uint8_t reply_code, double reply_timeout, ReplyFrame* reply, int tries)
{
  if (frame.size == 0)
    return Outcome::kRejected;
  Outcome r = Outcome::kTimeout;
  for (int i = 0; i < tries; ++i)
  {
    r = requestOnce(frame, reply_code, reply_timeout, reply);
    if (r == Outcome::kOk || r == Outcome::kRejected || r == Outcome::kDeviceLost || r == Outcome::kStopping)
      return r;
    if (r == Outcome::kTimeout && !probing_)
      listener_.onRequestTimeout();
    // After a NAK the LMS wants >= 30 ms of silence before the retry.
    if (!stop_.sleepFor(kNakPause))
      return Outcome::kStopping;
  }
  return r;
}

void LmsLink::quiesce()
{
  if (!port_.isOpen())
    return;
  const Frame f = makeStopContinuous(address_);
  if (port_.write(f.data(), f.size, kWriteTimeout) == IoStatus::kOk)
  {
    std::size_t n = 0;
    port_.read(rx_.data(), rx_.size(), kQuiesceWait, &n);
  }
}

}  // namespace sick_lms_driver
