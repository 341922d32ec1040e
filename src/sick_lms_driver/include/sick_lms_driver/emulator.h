/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file emulator.h
/// \brief ROS-free SICK LMS 2xx device emulator on a pseudo-terminal.
///
/// The emulator owns the master end of a pty and links the slave at a path
/// (e.g. /tmp/lms); a host opens that path like a serial port. It behaves as
/// a powered-on LMS291: 9600 Bd, ACK then the framed reply, NAK on a bad
/// CRC, silence on a wrong address, 92h on an invalid command, A0h of a baud
/// change at the old rate, B0h streaming limited by the native rotation rate
/// and the baud rate. The rate the host set on the slave is read back from
/// the master (ptys share termios); on a mismatch with the emulated device's
/// rate the bytes in both directions are garbled, as on a real line.
///
/// Parts: DeviceModel (commands, state, scan stream; emulator_device.h), its
/// WirePacer (byte times, garbling; wire_pacer.h), PtyLink (the pty and its
/// link; pty_link.h). Lms2xxEmulator runs them in one thread.
#ifndef SICK_LMS_DRIVER_EMULATOR_H
#define SICK_LMS_DRIVER_EMULATOR_H

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "sick_lms_driver/emulator_device.h"
#include "sick_lms_driver/emulator_options.h"
#include "sick_lms_driver/pty_link.h"

namespace sick_lms_driver
{

/// \brief The emulated LMS 2xx on a pty, in its own thread.
class Lms2xxEmulator
{
public:
  /// \param options  settings; options.link must be set
  explicit Lms2xxEmulator(const EmulatorOptions& options);
  ~Lms2xxEmulator();
  Lms2xxEmulator(const Lms2xxEmulator&) = delete;
  Lms2xxEmulator& operator=(const Lms2xxEmulator&) = delete;

  /// \brief Create the pty, link it and start the device thread.
  /// \param error  out: reason on failure
  /// \return false on failure (no link path, unsupported rate, pty or symlink not created)
  bool start(std::string* error = nullptr);

  /// \brief Stop the thread, close the pty and remove the link. Idempotent.
  void stop();

  /// \brief Replace the range source (default OrchardScene). Thread-safe.
  void setRangeSource(std::shared_ptr<RangeSource> source);

  /// \brief Run the device (its rotations and its line) on \p clock instead of the
  /// steady clock; call before start().
  ///
  /// Everything the device times (the 13.33 ms rotation, the byte time of its line,
  /// the reset, unplug durations) is then in that clock's seconds: on simulated time
  /// a 75 Hz scanner sends 75 scans per simulated second whatever the simulation's
  /// speed, and its bytes reach the pty time_scale times faster in wall time (a pty
  /// carries far more than any LMS rate, see the README). The clock may stand still
  /// or step; a clock that steps back is held at its newest reading.
  /// \param clock      the device's time [s], thread-safe, called from the device thread
  /// \param max_sleep  longest wait of the device loop [wall s]: the clock's seconds are
  ///                   not wall seconds, so the loop re-reads it at least this often
  void setClock(std::function<double()> clock, double max_sleep);

  /// \brief Unplug now: close the master, wait \p seconds, re-create the pty
  /// and re-link the path. Asynchronous; returns immediately.
  /// \param seconds  unplug duration [s]
  void unplug(double seconds);

  /// \brief Set the status-byte fault bits (pollution 0x80, implausible 0x40, error
  /// level 0x07) of every telegram from now on. Thread-safe.
  void setStatusFlags(uint8_t flags) { device_.setStatusFlags(flags); }

  /// \return a snapshot of the counters
  EmulatorStats stats() const { return counters_.snapshot(); }

  /// \return the rate the emulated device currently uses [Bd]
  uint32_t deviceBaud() const { return device_.baud(); }

  /// \return the path of the pty slave currently linked (empty when unplugged)
  std::string slaveName() const { return link_.slaveName(); }

  /// \return when the device's rotation 0 began, on its clock [s] (valid after start())
  double timelineStart() const { return t0_; }

  /// \return true while the device thread runs
  bool running() const { return running_.load(); }

private:
  void run();
  double now();

  EmulatorOptions opt_;
  EmulatorCounters counters_;
  DeviceModel device_;
  PtyLink link_;
  std::function<double()> clock_;
  double max_sleep_;
  double last_now_ = -1.0;
  double t0_ = 0.0;
  std::thread thread_;
  std::atomic<bool> stop_flag_{ false };
  std::atomic<bool> running_{ false };
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_H
