/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LMS_LINK_H
#define SICK_LMS_DRIVER_LMS_LINK_H

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "sick_lms_driver/arrival_clock.h"
#include "sick_lms_driver/serial_port.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{
/// How a step on the line ended; checked by every caller on the way up.
enum class Outcome
{
  kOk,          ///< done
  kTimeout,     ///< no ACK or no reply before the deadline
  kNak,         ///< the device answered 15h (bad checksum) on every try
  kRejected,    ///< 92h, or a reply saying "not possible"
  kDeviceLost,  ///< EIO/EOF/hang-up, a failed write, or a port that cannot be opened or set
  kStopping,    ///< stop() was called: unwind without touching the device further
};

/// Returns "ok", "timeout", "NAK", "rejected", "device lost" or "stopping".
const char* toString(Outcome outcome);

/// A stop request that interrupts the driver's waits (thread-safe).
class StopSignal
{
public:
  /// Requests the stop and wakes every sleepFor().
  void request();

  /// Clears a stop request (before a new start).
  void clear() { stop_ = false; }

  /// True once request() was called (and not cleared).
  bool requested() const { return stop_.load(); }

  /**
   * Waits @p seconds [s] or until the stop is requested.
   * @return false if the stop was requested
   */
  bool sleepFor(double seconds);

private:
  std::atomic<bool> stop_{ false };
  std::mutex mutex_;
  std::condition_variable wake_;
};

/// A framed reply to a request.
struct ReplyFrame
{
  std::vector<uint8_t> bytes;  ///< STX .. CRC of the matching reply
  /// The reply as a telegram view (CRC already checked).
  TelegramView view() const { return TelegramView(bytes.data(), bytes.size(), true); }
};

/// What LmsLink reports while it reads (called from the reading thread).
class LinkListener
{
public:
  virtual ~LinkListener() = default;
  /// The status byte of every telegram received.
  virtual void onStatusByte(uint8_t status) = 0;
  /**
   * A telegram that is not the reply to the pending request (e.g. a streamed B0h).
   * @param first_byte estimated arrival of its first byte
   */
  virtual void onTelegram(const TelegramView& telegram, ArrivalClock::Clock::time_point first_byte) = 0;
  /// The decoder's counters after each read.
  virtual void onDecoderStats(const DecoderStats& stats) = 0;
  /// A request timed out once the rate is known (timeouts while probing rates are expected).
  virtual void onRequestTimeout() = 0;
  /// Why the line failed (device lost, port refused).
  virtual void onError(const std::string& error) = 0;
};

/**
 * The request/acknowledge transaction layer on one serial port (ROS-free).
 *
 * Reads feed the host decoder and the arrival clock; ACK/NAK and the framed reply
 * of the pending request are matched here, every other telegram goes to the
 * listener. A request is written, then waits for the ACK (ack_timeout plus its own
 * wire time, extended while valid telegrams keep arriving) and the reply (its
 * reply timeout), and is tried again after a NAK or a timeout, 40 ms later.
 * Every wait is sliced to 0.1 s so that a stop request ends it promptly.
 * Nothing here throws: a port that cannot be opened or set is kDeviceLost.
 */
class LmsLink
{
public:
  using Clock = ArrivalClock::Clock;

  /**
   * @param address unit address 0..127
   * @param stop the stop request every wait checks
   * @param listener receives telegrams, counters and errors; must outlive the link
   */
  LmsLink(uint8_t address, StopSignal& stop, LinkListener& listener);
  LmsLink(const LmsLink&) = delete;
  LmsLink& operator=(const LmsLink&) = delete;

  /**
   * Opens @p path at @p baud [Bd] and clears the decoder.
   * @return kOk, or kDeviceLost with the reason sent to the listener
   */
  Outcome open(const std::string& path, int baud);

  /// Closes the port (no-op if closed).
  void close();

  /// True while the port is open.
  bool isOpen() const { return port_.isOpen(); }

  /**
   * Sets the host UART to @p baud [Bd] (and the byte time of the arrival clock).
   * @return kOk, or kDeviceLost with the reason sent to the listener
   */
  Outcome setBaud(int baud);

  /// Discards unread input and any partial frame in the decoder.
  void flushInput();

  /// Wait for an ACK after a request's last byte [s].
  void setAckTimeout(double seconds) { ack_timeout_ = seconds; }

  /**
   * While probing rates, timeouts are expected (not reported) and more garbage than
   * a frame without one valid telegram ends a request at once: a device streaming at
   * another rate, whose noise would sooner or later contain a 06h that looks like an ACK.
   */
  void setProbing(bool probing) { probing_ = probing; }

  /**
   * Reads what arrives within @p timeout_s [s] (at most 0.1 s) and dispatches it.
   * @return kOk (bytes read), kTimeout (none), kDeviceLost, or kStopping
   */
  Outcome readSome(double timeout_s);

  /**
   * Sends @p frame and waits for its ACK and a reply with command @p reply_code.
   * @param reply_timeout longest wait for the reply after the frame is on the wire [s]
   * @param reply receives the matching reply (may be null)
   * @param tries attempts after a NAK or a timeout (>= 1)
   * @return kOk; kRejected for 92h or an empty frame; the last failure otherwise
   */
  Outcome request(const Frame& frame, uint8_t reply_code, double reply_timeout, ReplyFrame* reply, int tries);

  /// Leaves the unit quiet before closing: 20h 25h, waiting no more than 50 ms for its answer.
  void quiesce();

  /// The arrival clock of the received stream.
  const ArrivalClock& arrival() const { return arrival_; }

  /// Sets the line's clock rate (ArrivalClock::setLineRate()); call from the reading thread.
  void setLineRate(double rate) { arrival_.setLineRate(rate); }

  /// The decoder's counters.
  const DecoderStats& decoderStats() const { return decoder_.stats(); }

  /// Path of the port (as given to open()).
  const std::string& path() const { return path_; }

private:
  Outcome requestOnce(const Frame& frame, uint8_t reply_code, double reply_timeout, ReplyFrame* reply);
  void dispatch(const TelegramView& telegram, uint64_t last_offset);
  void endRequest();

  uint8_t address_;
  StopSignal& stop_;
  LinkListener& listener_;
  SerialPort port_;
  std::string path_;
  TelegramDecoder decoder_;
  ArrivalClock arrival_;
  std::vector<uint8_t> rx_;
  double ack_timeout_ = 0.1;
  bool probing_ = false;

  // Matching of the pending request.
  uint8_t wanted_reply_ = 0;
  bool got_reply_ = false;
  bool got_ack_ = false;
  bool got_nak_ = false;
  bool got_incorrect_ = false;
  ReplyFrame* reply_out_ = nullptr;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LMS_LINK_H
