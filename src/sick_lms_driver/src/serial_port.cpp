/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/serial_port.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

namespace sick_lms_driver
{
namespace
{
int remainingMs(SerialPort::Clock::time_point deadline)
{
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SerialPort::Clock::now()).count();
  // Round up so a sub-millisecond remainder still waits instead of spinning.
  return left <= 0 ? 0 : static_cast<int>(left) + 1;
}

SerialPort::Clock::time_point deadlineAfter(double timeout_s)
{
  if (timeout_s < 0.0)
    timeout_s = 0.0;
  return SerialPort::Clock::now() +
         std::chrono::duration_cast<SerialPort::Clock::duration>(std::chrono::duration<double>(timeout_s));
}
}  // namespace

const char* toString(IoStatus status)
{
  static const char* const kNames[] = { "ok", "timeout", "device lost" };
  const auto i = static_cast<std::size_t>(status);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

SerialPort::~SerialPort() { close(); }

bool SerialPort::isSupportedBaud(int baud) { return isLmsBaud(baud); }

void SerialPort::open(const std::string& path, int baud)
{
  close();
  if (!isSupportedBaud(baud))
    throw SerialError("unsupported baud rate " + std::to_string(baud), EINVAL);
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
  {
    int err = errno;
    throw SerialError("cannot open " + path + ": " + std::strerror(err), err);
  }
  if (!isatty(fd))
  {
    ::close(fd);
    throw SerialError(path + " is not a tty", ENOTTY);
  }
  // A second opener (another driver, ModemManager, brltty) would steal bytes: claim the port.
  if (ioctl(fd, TIOCEXCL) != 0)
  {
    int err = errno;
    ::close(fd);
    throw SerialError("cannot claim " + path + " exclusively: " + std::strerror(err), err);
  }
  fd_ = fd;
  path_ = path;
  try
  {
    applyBaud(baud);
  }
  catch (...)
  {
    close();
    throw;
  }
  tcflush(fd_, TCIOFLUSH);
}

void SerialPort::close()
{
  if (fd_ >= 0)
  {
    // Drop unsent output so close() cannot wait on a stalled line.
    tcflush(fd_, TCIOFLUSH);
    ::close(fd_);
    fd_ = -1;
  }
}

void SerialPort::applyBaud(int baud)
{
  speed_t code = speedCodeOfBaud(baud);
  if (code == 0)
    throw SerialError("unsupported baud rate " + std::to_string(baud), EINVAL);
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0)
  {
    int err = errno;
    throw SerialError("tcgetattr on " + path_ + ": " + std::strerror(err), err);
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  // VMIN 1: with O_NONBLOCK an empty queue gives EAGAIN, so read() == 0 means a real EOF
  // (VMIN 0 would return 0 on an empty queue and hide a hang-up).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, code) != 0 || cfsetospeed(&tio, code) != 0)
    throw SerialError("rate " + std::to_string(baud) + " refused", EINVAL);
  if (tcsetattr(fd_, TCSANOW, &tio) != 0)
  {
    int err = errno;
    throw SerialError("tcsetattr " + std::to_string(baud) + " on " + path_ + ": " + std::strerror(err), err);
  }
  // tcsetattr succeeds if any one change took; read back to be sure the rate did.
  termios check{};
  if (tcgetattr(fd_, &check) != 0 || cfgetospeed(&check) != code)
    throw SerialError("rate " + std::to_string(baud) + " not accepted by " + path_, EINVAL);
}

void SerialPort::setBaud(int baud)
{
  if (fd_ < 0)
    throw SerialError("setBaud on a closed port", EBADF);
  applyBaud(baud);
}

int SerialPort::baud() const
{
  if (fd_ < 0)
    return 0;
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0)
    return 0;
  return baudOfSpeedCode(cfgetospeed(&tio));
}

IoStatus SerialPort::read(uint8_t* buf, std::size_t max, double timeout_s, std::size_t* n)
{
  *n = 0;
  if (fd_ < 0)
    return IoStatus::kDeviceLost;
  const auto deadline = deadlineAfter(timeout_s);
  for (;;)
  {
    ssize_t r = ::read(fd_, buf, max);
    if (r > 0)
    {
      *n = static_cast<std::size_t>(r);
      return IoStatus::kOk;
    }
    if (r == 0)
      return IoStatus::kDeviceLost;  // EOF: the other end is gone
    if (errno == EINTR)
      continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK)
      return IoStatus::kDeviceLost;  // EIO, ENODEV, ENXIO: unplugged or hung up
    pollfd p{ fd_, POLLIN, 0 };
    int ms = remainingMs(deadline);
    if (ms == 0)
      return IoStatus::kTimeout;
    int pr = ::poll(&p, 1, ms);
    if (pr < 0)
    {
      if (errno == EINTR)
        continue;
      return IoStatus::kDeviceLost;
    }
    if (pr == 0)
      return IoStatus::kTimeout;
    // POLLHUP with data still queued: drain it first; the next read reports the loss.
    if ((p.revents & (POLLERR | POLLNVAL)) != 0)
      return IoStatus::kDeviceLost;
    if ((p.revents & POLLHUP) != 0 && (p.revents & POLLIN) == 0)
      return IoStatus::kDeviceLost;
  }
}

IoStatus SerialPort::readExact(uint8_t* buf, std::size_t len, double timeout_s, std::size_t* n)
{
  *n = 0;
  const auto deadline = deadlineAfter(timeout_s);
  while (*n < len)
  {
    double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0.0)
      return IoStatus::kTimeout;
    std::size_t got = 0;
    IoStatus st = read(buf + *n, len - *n, left, &got);
    if (st != IoStatus::kOk)
      return st;
    *n += got;
  }
  return IoStatus::kOk;
}

IoStatus SerialPort::write(const uint8_t* data, std::size_t len, double timeout_s)
{
  if (fd_ < 0)
    return IoStatus::kDeviceLost;
  const auto deadline = deadlineAfter(timeout_s);
  std::size_t done = 0;
  while (done < len)
  {
    ssize_t w = ::write(fd_, data + done, len - done);
    if (w > 0)
    {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR)
      continue;
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
      return IoStatus::kDeviceLost;
    pollfd p{ fd_, POLLOUT, 0 };
    int ms = remainingMs(deadline);
    if (ms == 0)
      return IoStatus::kTimeout;
    int pr = ::poll(&p, 1, ms);
    if (pr < 0 && errno == EINTR)
      continue;
    if (pr < 0 || (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0)
      return IoStatus::kDeviceLost;
    if (pr == 0)
      return IoStatus::kTimeout;
  }
  return IoStatus::kOk;
}

void SerialPort::flush()
{
  if (fd_ >= 0)
    tcflush(fd_, TCIOFLUSH);
}

void SerialPort::flushInput()
{
  if (fd_ >= 0)
    tcflush(fd_, TCIFLUSH);
}

}  // namespace sick_lms_driver
