/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// The emulator node's private parameters (read by runRosEmulator, checked by test_defaults).
#include <algorithm>
#include <string>
#include <vector>

#include "emulator_ros.h"

namespace sick_lms_driver
{

std::string readEmulatorParams(ros::NodeHandle& pnh, EmulatorOptions* options, bool* wall_clock,
                               std::vector<std::string>* names_read)
{
  // pnh.param() with the value in force as its default: an unset parameter keeps it.
  auto param = [&pnh, names_read](const std::string& name, auto& value)
  {
    if (names_read)
      names_read->push_back(name);
    pnh.param(name, value, value);
  };
  param("link", options->link);
  int baud = static_cast<int>(options->baud);
  param("baud", baud);
  options->baud = static_cast<uint32_t>(baud);
  param("type", options->type);
  int corrupt = static_cast<int>(options->corrupt_every), garbage = static_cast<int>(options->garbage_every);
  param("corrupt_every", corrupt);
  param("garbage_every", garbage);
  param("drop_bytes", options->drop_bytes);
  int flags = options->status_flags, refuse = static_cast<int>(options->refuse_baud);
  param("status_flags", flags);
  param("refuse_baud", refuse);
  param("wall_clock", *wall_clock);
  if (flags < 0 || flags > 0xFF || (flags & ~kStatusFlagsMask) != 0)
    return "parameter ~status_flags: must use only bits 0xC7, got " + std::to_string(flags);
  options->status_flags = static_cast<uint8_t>(flags);
  options->refuse_baud = static_cast<uint32_t>(std::max(0, refuse));
  options->corrupt_every = static_cast<uint32_t>(std::max(0, corrupt));
  options->garbage_every = static_cast<uint32_t>(std::max(0, garbage));
  if (options->link.empty())
    return "parameter ~link (path of the pty symlink) is required";
  return "";
}

}  // namespace sick_lms_driver
