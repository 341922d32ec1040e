/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file telegram.h
/// \brief LMS 2xx telegram framing: constants, frame encoder, streaming decoder.
///
/// Frame (both directions): STX(02) ADR LEN(lo,hi) CMD data... [STATUS] CRC(lo,hi).
/// LEN counts CMD + data (+ STATUS in replies), not the CRC. Replies carry
/// ADR = 0x80 | address and end with a status byte before the CRC.
#ifndef SICK_LMS_DRIVER_TELEGRAM_H
#define SICK_LMS_DRIVER_TELEGRAM_H

#include <array>
#include <cstddef>
#include <cstdint>

namespace sick_lms_driver
{

constexpr uint8_t kStx = 0x02;                                    ///< start of every framed telegram
constexpr uint8_t kAck = 0x06;                                    ///< bare acknowledge byte (unframed)
constexpr uint8_t kNak = 0x15;                                    ///< bare not-acknowledge byte (bad checksum)
constexpr uint8_t kReplyAddressBit = 0x80;                        ///< sensor->host ADR = 0x80 | address
constexpr std::size_t kFrameOverhead = 6;                         ///< STX + ADR + LEN(2) + CRC(2) [bytes]
constexpr std::size_t kMaxFrameBytes = 812;                       ///< largest legal telegram on the wire [bytes]
constexpr std::size_t kMaxLen = kMaxFrameBytes - kFrameOverhead;  ///< largest legal LEN value

/// \brief A complete telegram held in a fixed buffer (no heap).
struct Frame
{
  std::array<uint8_t, kMaxFrameBytes> bytes{};  ///< STX .. CRC
  std::size_t size = 0;                         ///< bytes used; 0 = invalid/empty frame

  /// \return pointer to the first byte (STX)
  const uint8_t* data() const { return bytes.data(); }
  /// \return true if the frame holds a telegram
  bool valid() const { return size >= kFrameOverhead + 1; }
};

/// \brief Non-owning view of a decoded telegram (points into a decoder or a Frame).
///
/// For replies, data() excludes the status byte; for requests data() is all
/// bytes after the command byte.
class TelegramView
{
public:
  TelegramView() = default;
  /// \param bytes  STX .. CRC of a telegram whose checksum was verified
  /// \param size   total size [bytes]
  /// \param reply  true if it is a sensor->host telegram (has a status byte)
  TelegramView(const uint8_t* bytes, std::size_t size, bool reply) : bytes_(bytes), size_(size), reply_(reply) {}

  /// \return true if the view points at a telegram whose LEN matches its size
  /// (at least the code byte, plus the status byte for replies); the CRC is
  /// not checked here (verifyFrame())
  bool valid() const
  {
    return bytes_ != nullptr && size_ >= kFrameOverhead + 1 && size_ <= kMaxFrameBytes &&
           static_cast<std::size_t>(length()) + kFrameOverhead == size_ && length() >= (reply_ ? 2u : 1u);
  }
  /// \return the ADR byte as sent (0x80|address for replies)
  uint8_t address() const { return bytes_[1]; }
  /// \return the LEN field [bytes]
  uint16_t length() const { return static_cast<uint16_t>(bytes_[2] | (bytes_[3] << 8)); }
  /// \return the command (request) or reply code (e.g. 0xB0)
  uint8_t command() const { return bytes_[4]; }
  /// \return first data byte after the command byte
  const uint8_t* data() const { return bytes_ + 5; }
  /// \return number of data bytes (excluding command, status and CRC) [bytes]
  std::size_t dataSize() const { return length() - 1u - (reply_ ? 1u : 0u); }
  /// \return the status byte of a reply (0 for requests)
  uint8_t status() const { return reply_ ? bytes_[4 + length() - 1] : 0; }
  /// \return true for a sensor->host telegram
  bool isReply() const { return reply_; }
  /// \return all bytes STX .. CRC
  const uint8_t* bytes() const { return bytes_; }
  /// \return total size on the wire [bytes]
  std::size_t size() const { return size_; }

private:
  const uint8_t* bytes_ = nullptr;
  std::size_t size_ = 0;
  bool reply_ = false;
};

/// \brief Frame a host->sensor request.
/// \param address  unit address 0x00..0x7F (0 = default/broadcast)
/// \param payload  command byte followed by its data
/// \param size     payload size [bytes], 1..kMaxLen
/// \return the frame; size 0 if \p size is out of range
Frame encodeRequest(uint8_t address, const uint8_t* payload, std::size_t size);

/// \brief Frame a sensor->host reply (used by the emulator and tests).
/// \param address  unit address 0x00..0x7F; ADR on the wire is 0x80|address
/// \param payload  reply code followed by its data (no status byte)
/// \param size     payload size [bytes], 1..kMaxLen-1
/// \param status   status byte appended before the CRC (0x10 = healthy standard unit)
/// \return the frame; size 0 if \p size is out of range
Frame encodeReply(uint8_t address, const uint8_t* payload, std::size_t size, uint8_t status);

/// \brief Verify the checksum of a complete frame in place.
/// \param bytes  STX .. CRC
/// \param size   total size [bytes]
/// \return true if LEN is consistent with \p size and the CRC matches
bool verifyFrame(const uint8_t* bytes, std::size_t size);

/// \brief What the streaming decoder found.
enum class DecodeEvent : uint8_t
{
  kNone,      ///< all input consumed, nothing complete
  kTelegram,  ///< a verified telegram: TelegramDecoder::telegram()
  kAck,       ///< a bare 0x06 while a request was pending
  kNak,       ///< a bare 0x15 while a request was pending
  kCrcError,  ///< a well-formed header whose checksum failed (decoder resynchronises)
};

/// \brief Counters of the streaming decoder (monotonic since construction/reset).
struct DecoderStats
{
  uint64_t telegrams = 0;        ///< verified telegrams delivered
  uint64_t crc_errors = 0;       ///< candidate frames with a bad checksum
  uint64_t bad_lengths = 0;      ///< candidate frames with LEN out of range
  uint64_t resyncs = 0;          ///< times sync was lost (one per run of discarded bytes)
  uint64_t bytes_discarded = 0;  ///< bytes skipped while hunting for STX
  uint64_t acks = 0;             ///< ACK bytes reported
  uint64_t naks = 0;             ///< NAK bytes reported
};

/// \brief Which side's telegrams the decoder accepts.
enum class DecoderRole : uint8_t
{
  kHost,    ///< decode sensor->host replies: ADR must be 0x80|address, LEN >= 2 (code + status)
  kDevice,  ///< decode host->sensor requests: ADR must be address or 0x00, LEN >= 1
};

/// \brief Streaming LMS 2xx telegram decoder with resynchronisation.
///
/// Feed arbitrary chunks of the byte stream. The decoder hunts STX, checks
/// ADR, rejects LEN outside [min, kMaxLen] before buffering, checks the CRC,
/// and on any failure drops one byte and hunts again inside what it has
/// buffered, so a frame following garbage or a corrupt frame is still found.
/// All storage is a fixed buffer of 2 * kMaxFrameBytes; nothing is allocated
/// per telegram. Not thread-safe.
///
/// Usage:
/// \code
///   DecodeEvent ev;
///   do {
///     std::size_t used = 0;
///     ev = dec.feed(p, n, &used);
///     p += used; n -= used;
///     if (ev == DecodeEvent::kTelegram) handle(dec.telegram());
///   } while (ev != DecodeEvent::kNone);
/// \endcode
/// or simply dec.feedAll(p, n, callback).
class TelegramDecoder
{
public:
  /// \param role     which direction's telegrams to accept
  /// \param address  unit address 0x00..0x7F
  explicit TelegramDecoder(DecoderRole role = DecoderRole::kHost, uint8_t address = 0);

  /// \brief Consume input until an event occurs or the input is exhausted.
  /// \param data      input bytes (may be nullptr if \p size is 0)
  /// \param size      number of input bytes
  /// \param consumed  out: number of input bytes taken (<= size)
  /// \return kNone only when all input was taken and no complete event is
  ///         buffered; otherwise the event (call again with the rest).
  DecodeEvent feed(const uint8_t* data, std::size_t size, std::size_t* consumed);

  /// \brief Feed all bytes and call \p on_event(DecodeEvent, const TelegramView&) per event.
  template <class F>
  void feedAll(const uint8_t* data, std::size_t size, F&& on_event)
  {
    DecodeEvent ev;
    do
    {
      std::size_t used = 0;
      ev = feed(data, size, &used);
      data += used;
      size -= used;
      if (ev != DecodeEvent::kNone)
        on_event(ev, telegram_);
    } while (ev != DecodeEvent::kNone);
  }

  /// \return the telegram of the last kTelegram event; valid until the next feed()/reset()
  const TelegramView& telegram() const { return telegram_; }

  /// \brief Tell the decoder a request was sent: the next bare 0x06/0x15 found
  /// while hunting is reported as kAck/kNak (and clears the flag). Without
  /// it such bytes are discarded like any garbage.
  void setRequestPending(bool pending) { request_pending_ = pending; }
  /// \return true while an ACK/NAK would be reported
  bool requestPending() const { return request_pending_; }

  /// \brief Drop all buffered bytes (e.g. after a baud change or reopen); counters kept.
  void clear();
  /// \brief Zero the counters.
  void resetStats() { stats_ = DecoderStats(); }
  /// \return the counters
  const DecoderStats& stats() const { return stats_; }
  /// \return number of bytes currently buffered (a partial frame) [bytes]
  std::size_t buffered() const { return end_ - begin_; }

private:
  DecodeEvent process();
  void discardOne();

  DecoderRole role_;
  uint8_t address_;
  bool request_pending_ = false;
  bool in_sync_ = true;
  bool pending_release_ = false;
  std::size_t release_size_ = 0;
  std::array<uint8_t, 2 * kMaxFrameBytes> buf_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  TelegramView telegram_;
  DecoderStats stats_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_TELEGRAM_H
