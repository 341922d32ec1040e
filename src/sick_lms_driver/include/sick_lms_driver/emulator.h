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

  /// \brief Unplug now: close the master, wait \p seconds, re-create the pty
  /// and re-link the path. Asynchronous; returns immediately.
  /// \param seconds  unplug duration [s]
  void unplug(double seconds);

  /// \return a snapshot of the counters
  EmulatorStats stats() const { return counters_.snapshot(); }

  /// \return the rate the emulated device currently uses [Bd]
  uint32_t deviceBaud() const { return device_.baud(); }

  /// \return the path of the pty slave currently linked (empty when unplugged)
  std::string slaveName() const { return link_.slaveName(); }

  /// \return true while the device thread runs
  bool running() const { return running_.load(); }

private:
  void run();

  EmulatorOptions opt_;
  EmulatorCounters counters_;
  DeviceModel device_;
  PtyLink link_;
  std::thread thread_;
  std::atomic<bool> stop_flag_{ false };
  std::atomic<bool> running_{ false };
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_H
