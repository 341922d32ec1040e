/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file emulator_options.h
/// \brief Settings, counters and range sources of the LMS 2xx emulator (ROS-free).
#ifndef SICK_LMS_DRIVER_EMULATOR_OPTIONS_H
#define SICK_LMS_DRIVER_EMULATOR_OPTIONS_H

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

namespace sick_lms_driver
{

/// \brief Supplies the ranges the emulated scanner measures.
class RangeSource
{
public:
  virtual ~RangeSource() = default;
  /// \brief Fill \p n ranges at angles angle_min + i * increment (laser frame,
  /// 0 ahead, CCW positive). Called from the emulator thread.
  /// \param angle_min  angle of the first ray [rad]
  /// \param increment  angle between rays [rad]
  /// \param n          number of rays
  /// \param ranges     out: ranges [m]; +Inf (or > 81.83 m) = no return
  virtual void fill(double angle_min, double increment, std::size_t n, float* ranges) = 0;
};

/// \brief Built-in scene: two rows of round trunks either side of the lane.
///
/// Scanner at the lane centre facing along the rows (+x). Rows at
/// y = +-row_half_width, trunks every tree_spacing starting at x = tree_offset,
/// radius trunk_radius. Exact ray/circle intersection.
class OrchardScene : public RangeSource
{
public:
  double row_half_width = 1.5;  ///< lateral distance of each row from the scanner [m]
  double tree_spacing = 1.0;    ///< distance between trunks along a row [m]
  double tree_offset = 0.5;     ///< x of the first trunk ahead and behind (x = offset + k*spacing) [m]
  double trunk_radius = 0.08;   ///< trunk radius [m]
  double max_range = 80.0;      ///< beyond this: no return [m]
  int trees_per_side = 100;     ///< trunks modelled per row ahead and behind

  /// \brief Ray-cast one ray.
  /// \param angle  ray angle [rad]
  /// \return range to the first trunk [m], +Inf if none within max_range
  float rayCast(double angle) const;

  void fill(double angle_min, double increment, std::size_t n, float* ranges) override;
};

/// \brief Emulator settings (see lms2xx_emulator --help).
struct EmulatorOptions
{
  std::string link;                         ///< path of the slave symlink (required)
  std::string type = "LMS291;S05;V02.10 ";  ///< BAh/90h type string
  uint32_t baud = 9600;                     ///< rate the device starts at [Bd]
  uint8_t address = 0;                      ///< unit address
  uint32_t corrupt_every = 0;               ///< corrupt the CRC of every Nth B0h telegram (0 off)
  double drop_bytes = 0.0;                  ///< probability of dropping each sent byte [0..1]
  uint32_t garbage_every = 0;  ///< inject a burst of garbage (with stray 06/15) before every Nth telegram (0 off)
  double unplug_at = -1.0;     ///< unplug this long after start [s] (< 0 off)
  double unplug_for = 1.0;     ///< duration of that unplug [s]
  uint32_t seed = 1;           ///< random seed (faults, noise)
  bool send_power_on = false;  ///< send 90h at start-up (a freshly powered unit)
  uint8_t status_flags = 0;    ///< bits ORed into every status byte (kStatusFlagsMask: 0x80 pollution,
                               ///< 0x40 implausible values, 0x07 error level); changeable at run time
  uint32_t refuse_baud = 0;    ///< answer a switch to this rate [Bd] with A0h 02 "not possible" (0 off)
};

/// Status-byte bits the emulator lets a user set: pollution (7), implausible values (6),
/// error level (0-2). Bits 3-5 (data source, RESTART input) describe the unit, not faults.
constexpr uint8_t kStatusFlagsMask = 0xC7;

/// \brief Emulator counters (thread-safe snapshot via Lms2xxEmulator::stats()).
struct EmulatorStats
{
  uint64_t requests = 0;          ///< valid request telegrams received
  uint64_t naks = 0;              ///< NAKs sent (bad CRC)
  uint64_t incorrect = 0;         ///< 92h sent
  uint64_t scans_sent = 0;        ///< B0h telegrams written
  uint64_t scans_corrupted = 0;   ///< B0h telegrams sent with a bad CRC
  uint64_t bytes_dropped = 0;     ///< bytes dropped by --drop-bytes
  uint64_t garbage_bursts = 0;    ///< garbage bursts injected
  uint64_t unplugs = 0;           ///< unplug cycles done
  uint64_t mismatched_bytes = 0;  ///< bytes received while host and device rates differ
  uint64_t baud_switches = 0;     ///< successful 20h 4xh
};

/// \brief The emulator's counters behind a mutex, shared by its parts.
class EmulatorCounters
{
public:
  /// \brief Apply \p f(EmulatorStats&) under the lock.
  template <class F>
  void update(F&& f)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f(stats_);
  }
  /// \return a snapshot
  EmulatorStats snapshot() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

private:
  mutable std::mutex mutex_;
  EmulatorStats stats_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_OPTIONS_H
