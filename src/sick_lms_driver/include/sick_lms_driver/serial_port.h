/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_SERIAL_PORT_H
#define SICK_LMS_DRIVER_SERIAL_PORT_H

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sick_lms_driver/line_speed.h"

namespace sick_lms_driver
{
/// Outcome of a read or write on the serial port.
enum class IoStatus
{
  kOk,          ///< at least one byte moved
  kTimeout,     ///< the deadline passed with nothing moved
  kDeviceLost,  ///< EIO, EOF, POLLHUP, ENODEV, ENXIO: the device is gone; close and reopen
};

/// Returns a short name for @p status ("ok", "timeout", "device lost").
const char* toString(IoStatus status);

/// Thrown when the port cannot be opened or configured (missing device, busy, unsupported rate).
class SerialError : public std::runtime_error
{
public:
  /// @param what message; @param err errno value at the failure (0 if none).
  SerialError(const std::string& what, int err) : std::runtime_error(what), errno_(err) {}
  /// errno value that caused the failure (0 if none).
  int errnoValue() const { return errno_; }

private:
  int errno_;
};

/**
 * A raw 8N1 serial port for the LMS 2xx (ROS-free).
 *
 * Opened with O_NOCTTY|O_NONBLOCK and claimed exclusively (TIOCEXCL), in raw
 * mode (cfmakeraw), without flow control. Rates: 9600, 19200, 38400 and
 * 500000 Bd, the last through the standard B500000 termios constant. Every
 * blocking call takes a deadline and waits with poll(); a vanished device is
 * reported as IoStatus::kDeviceLost, never as a hang.
 */
class SerialPort
{
public:
  using Clock = std::chrono::steady_clock;

  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /**
   * Opens @p path, claims it exclusively and sets raw 8N1 at @p baud.
   * Closes a port that was already open first.
   * @param path device path, e.g. /dev/ttyUSB0 (a symlink is fine)
   * @param baud line rate in Bd (9600, 19200, 38400 or 500000)
   * @throws SerialError if the path cannot be opened, is already claimed, or the rate is refused
   */
  void open(const std::string& path, int baud);

  /// Closes the port (no-op if closed). Never blocks.
  void close();

  /// True while a file descriptor is held.
  bool isOpen() const { return fd_ >= 0; }

  /// Path given to the last open().
  const std::string& path() const { return path_; }

  /**
   * Changes the line rate immediately (TCSANOW). Call it only once the
   * output at the old rate is on the wire (e.g. after its reply arrived);
   * tcdrain is not used because it can block forever on a stalled line.
   * @param baud line rate in Bd (9600, 19200, 38400 or 500000)
   * @throws SerialError if the rate is unsupported or the port refuses it
   */
  void setBaud(int baud);

  /**
   * Reads the rate the tty is actually set to (tcgetattr), in Bd.
   * @return the rate, or 0 if closed or the speed code is not one of ours
   */
  int baud() const;

  /// True for 9600, 19200, 38400 and 500000.
  static bool isSupportedBaud(int baud);

  /**
   * Reads up to @p max bytes; returns as soon as any byte is available.
   * @param buf destination
   * @param max capacity of @p buf in bytes
   * @param timeout_s longest wait in seconds (0: poll once)
   * @param[out] n bytes read (0 unless kOk)
   * @return kOk, kTimeout or kDeviceLost
   */
  IoStatus read(uint8_t* buf, std::size_t max, double timeout_s, std::size_t* n);

  /**
   * Reads exactly @p len bytes or fails at the deadline.
   * @param timeout_s deadline for the whole read in seconds
   * @param[out] n bytes read, also on failure
   */
  IoStatus readExact(uint8_t* buf, std::size_t len, double timeout_s, std::size_t* n);

  /**
   * Writes all @p len bytes before the deadline.
   * @param timeout_s deadline for the whole write in seconds
   * @return kOk when all bytes were handed to the tty, kTimeout if the line stalled, kDeviceLost
   */
  IoStatus write(const uint8_t* data, std::size_t len, double timeout_s);

  /// Discards unread input and unsent output (tcflush TCIOFLUSH).
  void flush();

  /// Discards unread input only.
  void flushInput();

  /// The file descriptor (-1 if closed), for tests.
  int fd() const { return fd_; }

private:
  void applyBaud(int baud);

  int fd_ = -1;
  std::string path_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_SERIAL_PORT_H
