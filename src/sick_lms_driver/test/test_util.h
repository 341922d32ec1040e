/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/**
 * @file test_util.h
 * @brief Helpers shared by the sick_lms_driver tests (no ROS): waiting for a
 * condition with a deadline (also under a lock, for state a ROS spinner fills
 * in), unique link paths, a raw pty pair, a host client that talks to an LMS
 * (or the emulator) through a tty path, running a command and capturing its
 * output, waiting for a child process, counting heap allocations.
 */
#ifndef SICK_LMS_DRIVER_TEST_UTIL_H
#define SICK_LMS_DRIVER_TEST_UTIL_H

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{
namespace test
{
using Steady = std::chrono::steady_clock;

/// Seconds on the steady clock since @p t0 [s].
inline double secondsSince(Steady::time_point t0) { return std::chrono::duration<double>(Steady::now() - t0).count(); }

/// The steady clock as seconds [s].
inline double steadySeconds() { return std::chrono::duration<double>(Steady::now().time_since_epoch()).count(); }

/**
 * Polls @p cond every @p poll_s [s] until it holds or @p timeout_s [s] passed.
 * @return the last value of @p cond
 */
inline bool waitFor(const std::function<bool()>& cond, double timeout_s, double poll_s = 0.005)
{
  const Steady::time_point t0 = Steady::now();
  while (secondsSince(t0) < timeout_s)
  {
    if (cond())
      return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return cond();
}

/**
 * waitFor() with @p m held while @p cond is evaluated: for a condition on state
 * that callbacks on another thread (e.g. a ROS AsyncSpinner) fill in under @p m.
 * Polls every @p poll_s [s] up to @p timeout_s [s].
 * @return the last value of @p cond
 */
template <class Mutex>
bool waitForLocked(Mutex& m, const std::function<bool()>& cond, double timeout_s, double poll_s = 0.005)
{
  return waitFor(
      [&]
      {
        std::lock_guard<Mutex> lock(m);
        return cond();
      },
      timeout_s, poll_s);
}

/// A path under /tmp unique to this process and @p tag.
inline std::string uniquePath(const std::string& tag)
{
  return "/tmp/sick_lms_test_" + std::to_string(getpid()) + "_" + tag;
}

/// Waits until @p path exists (@p present) or is gone, up to @p timeout_s [s].
inline bool waitForPath(const std::string& path, bool present, double timeout_s)
{
  return waitFor([&] { return (::access(path.c_str(), F_OK) == 0) == present; }, timeout_s, 0.01);
}

/// Sets @p fd raw at @p baud [Bd] (both directions).
inline bool setRaw(int fd, int baud)
{
  termios t{};
  if (tcgetattr(fd, &t) != 0)
    return false;
  cfmakeraw(&t);
  cfsetispeed(&t, speedCodeOfBaud(baud));
  cfsetospeed(&t, speedCodeOfBaud(baud));
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

/**
 * Reads @p fd until at least @p want bytes arrived or @p timeout_s [s] passed
 * (read errors, e.g. EIO while a pty has no other end, count as nothing read).
 * @return the bytes read, fewer than @p want on a timeout
 */
inline std::vector<uint8_t> readFd(int fd, std::size_t want, double timeout_s)
{
  std::vector<uint8_t> out;
  const Steady::time_point t0 = Steady::now();
  while (out.size() < want && secondsSince(t0) < timeout_s)
  {
    pollfd p{ fd, POLLIN, 0 };
    if (::poll(&p, 1, 10) <= 0)
      continue;
    uint8_t b[1024];
    const ssize_t r = ::read(fd, b, sizeof(b));
    if (r > 0)
      out.insert(out.end(), b, b + r);
  }
  return out;
}

/**
 * A pseudo-terminal pair: the test holds the master (raw, non-blocking) and a
 * port under test opens slavePath(). The opener's slave fd is closed, so closing
 * the master hangs the line up.
 */
class PtyPair
{
public:
  PtyPair() = default;
  ~PtyPair() { closeMaster(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /// Creates the pair; false on failure.
  bool open()
  {
    closeMaster();
    char name[128];
    int slave = -1;
    if (openpty(&master_, &slave, name, nullptr, nullptr) != 0)
      return false;
    slave_path_ = name;
    termios tio{};
    tcgetattr(master_, &tio);
    cfmakeraw(&tio);
    tcsetattr(master_, TCSANOW, &tio);
    ::close(slave);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    return true;
  }

  /// Closes the master end (a hang-up for the slave's opener).
  void closeMaster()
  {
    if (master_ >= 0)
      ::close(master_);
    master_ = -1;
  }

  /// The master fd (-1 once closed).
  int master() const { return master_; }

  /// Path of the slave end.
  const std::string& slavePath() const { return slave_path_; }

  /// Writes @p bytes to the master; true if all went.
  bool write(const std::vector<uint8_t>& bytes)
  {
    return ::write(master_, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
  }

  /// Reads from the master until @p want bytes arrived or @p timeout_s [s] passed.
  std::vector<uint8_t> read(std::size_t want, double timeout_s) { return readFd(master_, want, timeout_s); }

private:
  int master_ = -1;
  std::string slave_path_;
};

/// One decoder event seen by HostClient.
struct Event
{
  DecodeEvent type;
  std::vector<uint8_t> bytes;  ///< the telegram (kTelegram only)
  double t;                    ///< steady seconds when its chunk was read [s]
  /// The telegram as a view (CRC already checked).
  TelegramView view() const { return TelegramView(bytes.data(), bytes.size(), true); }
  /// Command byte of the telegram (0 for ACK/NAK).
  uint8_t code() const { return bytes.size() > 4 ? bytes[4] : 0; }
};

/// The first telegram with @p code among @p events (null if none).
inline const Event* findTelegram(const std::vector<Event>& events, uint8_t code)
{
  for (const auto& e : events)
    if (e.type == DecodeEvent::kTelegram && e.code() == code)
      return &e;
  return nullptr;
}

/// A minimal host on a tty path: raw termios, whole-frame writes, a host decoder with ACK tracking.
class HostClient
{
public:
  ~HostClient() { close(); }

  /// Opens @p path raw at @p baud [Bd].
  bool open(const std::string& path, int baud)
  {
    close();
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0)
      return false;
    return setBaud(baud);
  }

  /// Closes the tty (no-op if closed).
  void close()
  {
    if (fd_ >= 0)
      ::close(fd_);
    fd_ = -1;
  }

  /// Switches the host side to @p baud [Bd] and drops a partial frame.
  bool setBaud(int baud)
  {
    decoder_.clear();
    return setRaw(fd_, baud);
  }

  /// Discards unread input.
  void flushInput()
  {
    tcflush(fd_, TCIFLUSH);
    decoder_.clear();
  }

  /// Writes @p f whole and expects an ACK/NAK next; false if the write fell short.
  bool send(const Frame& f)
  {
    decoder_.setRequestPending(true);
    return ::write(fd_, f.data(), f.size) == static_cast<ssize_t>(f.size);
  }

  /**
   * Reads until @p done returns true or @p timeout_s [s] passed.
   * @return false on a read error or hang-up
   */
  bool readFor(double timeout_s, const std::function<bool(const Event&)>& done)
  {
    const double end = steadySeconds() + timeout_s;
    uint8_t buf[4096];
    bool finished = false;
    while (!finished)
    {
      const double left = end - steadySeconds();
      if (left <= 0)
        return true;
      pollfd p{ fd_, POLLIN, 0 };
      const int r = ::poll(&p, 1, static_cast<int>(std::ceil(left * 1000)));
      if (r <= 0)
        continue;
      if (p.revents & (POLLHUP | POLLERR))
        return false;
      const ssize_t n = ::read(fd_, buf, sizeof(buf));
      if (n < 0 && errno == EAGAIN)
        continue;
      if (n <= 0)
        return false;
      const double t = steadySeconds();
      decoder_.feedAll(buf, static_cast<std::size_t>(n),
                       [&](DecodeEvent ev, const TelegramView& v)
                       {
                         if (finished)
                           return;
                         Event e{ ev, {}, t };
                         if (ev == DecodeEvent::kTelegram)
                           e.bytes.assign(v.bytes(), v.bytes() + v.size());
                         finished = done(e);
                       });
    }
    return true;
  }

  /// Sends @p f and collects events until a telegram with @p code arrives or @p timeout_s [s] passed.
  std::vector<Event> transact(const Frame& f, uint8_t code, double timeout_s = 1.0)
  {
    std::vector<Event> ev;
    if (!send(f))
      return ev;
    readFor(timeout_s,
            [&](const Event& e)
            {
              ev.push_back(e);
              return e.type == DecodeEvent::kTelegram && e.code() == code;
            });
    return ev;
  }

  /// Sends @p f and returns the telegram with @p code (empty if none within @p timeout_s [s]).
  std::vector<uint8_t> ask(const Frame& f, uint8_t code, double timeout_s = 1.0)
  {
    const std::vector<Event> ev = transact(f, code, timeout_s);
    const Event* e = findTelegram(ev, code);
    return e != nullptr ? e->bytes : std::vector<uint8_t>();
  }

  /// The decoder's counters.
  const DecoderStats& stats() const { return decoder_.stats(); }

  /// The tty fd (-1 if closed).
  int fd() const { return fd_; }

private:
  int fd_ = -1;
  TelegramDecoder decoder_{ DecoderRole::kHost, 0 };
};

/// What a command printed (stdout and stderr, non-empty lines) and its exit status.
struct CommandResult
{
  int exit_code = -1;  ///< the exit status, 128 + signal when killed, -1 when it could not run
  std::vector<std::string> lines;
};

/// A wait() status as an exit code: the exit status, or 128 + signal when a signal ended it.
inline int exitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

/**
 * Waits up to @p timeout_s [s] (polling every @p poll_s [s]) for the child @p pid
 * to end; one that overruns is killed (SIGKILL) and reaped.
 * @return its exitCode(), -1 when it overran or @p pid is no child of this process
 */
inline int waitExit(pid_t pid, double timeout_s, double poll_s = 0.01)
{
  if (pid <= 0)
    return -1;
  int status = 0;
  pid_t r = 0;  // 0 while it runs, pid once reaped, -1 if it is no child
  waitFor(
      [&]
      {
        r = waitpid(pid, &status, WNOHANG);
        return r != 0;
      },
      timeout_s, poll_s);
  if (r == pid)
    return exitCode(status);
  if (r == 0)
  {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  return -1;
}

/// Runs @p cmd with /bin/sh, stderr joined to stdout, and waits for it to end.
inline CommandResult runCommand(const std::string& cmd)
{
  CommandResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr)
    return r;
  char buf[1024];
  while (fgets(buf, sizeof(buf), p) != nullptr)
  {
    std::string line(buf);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
      line.pop_back();
    if (!line.empty())
      r.lines.push_back(line);
  }
  r.exit_code = exitCode(pclose(p));
  return r;
}

/// Heap allocations (operator new calls) so far in this process; defined by
/// alloc_counter.cpp, which a test binary links to count them.
std::uint64_t allocationCount();

/// Heap allocations (operator new calls) so far on the calling thread (alloc_counter.cpp).
std::uint64_t threadAllocationCount();

}  // namespace test
}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_TEST_UTIL_H
