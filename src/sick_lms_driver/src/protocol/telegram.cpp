/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/telegram.h"

#include <algorithm>
#include <cstring>

#include "sick_lms_driver/crc.h"

namespace sick_lms_driver
{
namespace
{

Frame encode(uint8_t adr, const uint8_t* payload, std::size_t size, bool with_status, uint8_t status)
{
  Frame f;
  const std::size_t len = size + (with_status ? 1 : 0);
  if (payload == nullptr || size == 0 || len > kMaxLen)
    return f;
  uint8_t* b = f.bytes.data();
  b[0] = kStx;
  b[1] = adr;
  b[2] = static_cast<uint8_t>(len & 0xFF);
  b[3] = static_cast<uint8_t>(len >> 8);
  std::memcpy(b + 4, payload, size);
  if (with_status)
    b[4 + size] = status;
  const uint16_t crc = crc16(b, 4 + len);
  b[4 + len] = static_cast<uint8_t>(crc & 0xFF);
  b[5 + len] = static_cast<uint8_t>(crc >> 8);
  f.size = len + kFrameOverhead;
  return f;
}

}  // namespace

Frame encodeRequest(uint8_t address, const uint8_t* payload, std::size_t size)
{
  return encode(static_cast<uint8_t>(address & 0x7F), payload, size, false, 0);
}

Frame encodeReply(uint8_t address, const uint8_t* payload, std::size_t size, uint8_t status)
{
  return encode(static_cast<uint8_t>(kReplyAddressBit | (address & 0x7F)), payload, size, true, status);
}

bool verifyFrame(const uint8_t* bytes, std::size_t size)
{
  if (bytes == nullptr || size < kFrameOverhead + 1 || size > kMaxFrameBytes || bytes[0] != kStx)
    return false;
  const std::size_t len = static_cast<std::size_t>(bytes[2] | (bytes[3] << 8));
  if (len + kFrameOverhead != size)
    return false;
  const uint16_t crc = crc16(bytes, 4 + len);
  return bytes[4 + len] == (crc & 0xFF) && bytes[5 + len] == (crc >> 8);
}

TelegramDecoder::TelegramDecoder(DecoderRole role, uint8_t address)
  : role_(role), address_(static_cast<uint8_t>(address & 0x7F))
{
}

void TelegramDecoder::clear()
{
  begin_ = end_ = 0;
  pending_release_ = false;
  release_size_ = 0;
  in_sync_ = true;
  telegram_ = TelegramView();
}

void TelegramDecoder::discardOne()
{
  ++begin_;
  ++stats_.bytes_discarded;
  if (in_sync_)
  {
    ++stats_.resyncs;
    in_sync_ = false;
  }
}

// Examines the buffered bytes; returns an event or kNone when more input is needed.
DecodeEvent TelegramDecoder::process()
{
  const std::size_t min_len = role_ == DecoderRole::kHost ? 2 : 1;
  while (begin_ < end_)
  {
    const uint8_t* b = buf_.data() + begin_;
    const std::size_t n = end_ - begin_;
    if (b[0] != kStx)
    {
      if (request_pending_ && (b[0] == kAck || b[0] == kNak))
      {
        const bool ack = b[0] == kAck;
        ++begin_;
        request_pending_ = false;
        in_sync_ = true;
        if (ack)
        {
          ++stats_.acks;
          return DecodeEvent::kAck;
        }
        ++stats_.naks;
        return DecodeEvent::kNak;
      }
      discardOne();
      continue;
    }
    if (n < 2)
      return DecodeEvent::kNone;
    const bool adr_ok =
        role_ == DecoderRole::kHost ? b[1] == (kReplyAddressBit | address_) : (b[1] == address_ || b[1] == 0x00);
    if (!adr_ok)
    {
      discardOne();
      continue;
    }
    if (n < 4)
      return DecodeEvent::kNone;
    const std::size_t len = static_cast<std::size_t>(b[2] | (b[3] << 8));
    if (len < min_len || len > kMaxLen)
    {
      // Rejected before buffering: a corrupt LEN can never make us wait for, or copy, more than 812 bytes.
      ++stats_.bad_lengths;
      discardOne();
      continue;
    }
    const std::size_t total = len + kFrameOverhead;
    if (n < total)
      return DecodeEvent::kNone;
    const uint16_t crc = crc16(b, 4 + len);
    if (b[4 + len] != (crc & 0xFF) || b[5 + len] != (crc >> 8))
    {
      ++stats_.crc_errors;
      discardOne();
      return DecodeEvent::kCrcError;
    }
    telegram_ = TelegramView(b, total, role_ == DecoderRole::kHost);
    // The bytes stay in place until the next feed() so the view remains valid.
    pending_release_ = true;
    release_size_ = total;
    in_sync_ = true;
    ++stats_.telegrams;
    return DecodeEvent::kTelegram;
  }
  return DecodeEvent::kNone;
}

DecodeEvent TelegramDecoder::feed(const uint8_t* data, std::size_t size, std::size_t* consumed)
{
  *consumed = 0;
  if (pending_release_)
  {
    begin_ += release_size_;
    pending_release_ = false;
    telegram_ = TelegramView();
  }
  for (;;)
  {
    const DecodeEvent ev = process();
    if (ev != DecodeEvent::kNone)
      return ev;
    if (*consumed >= size)
      return DecodeEvent::kNone;
    // Compact so a whole frame always fits after begin_.
    if (begin_ > 0 && (begin_ == end_ || end_ + kMaxFrameBytes > buf_.size()))
    {
      std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    // Take as many bytes as the frame in progress can use (at least one), so
    // whole telegrams are copied in one go but nothing past them is buffered twice.
    std::size_t want = 1;
    const std::size_t n = end_ - begin_;
    if (n >= 4 && buf_[begin_] == kStx)
    {
      const std::size_t len = static_cast<std::size_t>(buf_[begin_ + 2] | (buf_[begin_ + 3] << 8));
      if (len <= kMaxLen && len + kFrameOverhead > n)
        want = len + kFrameOverhead - n;
    }
    else if (n == 0)
    {
      // Skip garbage quickly without buffering it.
      const uint8_t* p = data + *consumed;
      const uint8_t* e = data + size;
      while (p < e && *p != kStx && !(request_pending_ && (*p == kAck || *p == kNak)))
      {
        ++p;
        ++stats_.bytes_discarded;
        if (in_sync_)
        {
          ++stats_.resyncs;
          in_sync_ = false;
        }
      }
      *consumed = static_cast<std::size_t>(p - data);
      if (p == e)
        return DecodeEvent::kNone;
      want = std::min<std::size_t>(4, size - *consumed);
    }
    const std::size_t room = buf_.size() - end_;
    const std::size_t take = std::min({ want, size - *consumed, room });
    std::memcpy(buf_.data() + end_, data + *consumed, take);
    end_ += take;
    *consumed += take;
  }
}

}  // namespace sick_lms_driver
