/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file pty_link.h
/// \brief The emulator's end of the line: a pseudo-terminal whose slave is linked
/// at a path that a host opens like a serial port.
#ifndef SICK_LMS_DRIVER_PTY_LINK_H
#define SICK_LMS_DRIVER_PTY_LINK_H

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

#include "sick_lms_driver/wire_pacer.h"

namespace sick_lms_driver
{
/// \brief A pty (both ends raw, non-blocking) with its slave symlinked at a path.
///
/// The emulator holds a slave fd too: it keeps the line (and the host's termios)
/// alive while the host closes and reopens, and stops POLLHUP spinning on the
/// master. The rate the host set is read back from the master (a pty shares one
/// termios). Closing the master is an unplug: the host sees EIO/hang-up.
class PtyLink : public WireEnd
{
public:
  /// \param link_path where to link the slave; a stale symlink there is replaced
  explicit PtyLink(std::string link_path);
  ~PtyLink() override;
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;

  /// \brief Create the pty and link it.
  /// \param error out: reason on failure (may be null)
  /// \return false if the pty or the symlink could not be created (e.g. a regular file at the path)
  bool create(std::string* error);

  /// \brief Close both ends; remove the link if \p remove_link (and it is a symlink).
  void close(bool remove_link);

  /// \return true while the master is open
  bool isOpen() const { return master_ >= 0; }

  /// \return the master fd, for poll() (-1 when closed)
  int fd() const { return master_; }

  /// \brief Read what the host sent (non-blocking).
  /// \return bytes read; 0 if none (or closed)
  std::size_t read(uint8_t* buf, std::size_t max);

  std::size_t write(const uint8_t* bytes, std::size_t n) override;
  uint32_t hostBaud() const override;

  /// \return the slave's path while linked, else empty (thread-safe)
  std::string slaveName() const;

  /// \return the link path
  const std::string& linkPath() const { return link_; }

private:
  std::string link_;
  int master_ = -1;
  int slave_ = -1;
  mutable std::mutex name_mutex_;
  std::string slave_name_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_PTY_LINK_H
