/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file scan_assembler.h
/// \brief Builds complete scans (metres, REP 117) from B0h telegrams.
///
/// Complete scans (count-word bit 13 clear) pass straight through: the value
/// count gives the variant (181/361 values = 180 deg at 1/0.5 deg; 101/201/401
/// = 100 deg at 1/0.5/0.25 deg). Interlaced partial scans (20h 2Ah or 30h 08h;
/// bit 13 set) come one rotation per telegram, 1 deg apart, shifted by the
/// raster 0/1/2/3 = 0/0.25/0.50/0.75 deg, with 181/180/180/180 values over
/// 180 deg; they are merged into one scan at the requested resolution.
/// Angles: 0 ahead, counter-clockwise positive (REP 103), first value at
/// angle_min (-90 deg for 180 deg scans, -50 deg for 100 deg scans).
#ifndef SICK_LMS_DRIVER_SCAN_ASSEMBLER_H
#define SICK_LMS_DRIVER_SCAN_ASSEMBLER_H

#include <array>
#include <cstddef>
#include <cstdint>

#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_timing.h"

namespace sick_lms_driver
{

/// \brief Largest assembled scan: 180 deg at 0.25 deg [values].
constexpr std::size_t kMaxScanValues = 721;

/// \brief A complete scan in metres (fixed storage).
struct AssembledScan
{
  std::array<float, kMaxScanValues> ranges{};  ///< REP 117 ranges [m] (+Inf no return, NaN invalid)
  std::size_t size = 0;                        ///< number of ranges
  double angle_min = 0.0;                      ///< angle of ranges[0] [rad]
  double angle_increment = 0.0;                ///< angle between consecutive ranges [rad]
  uint32_t rotations = 1;                      ///< mirror rotations the scan spans (1, 2, 3 or 4)
  uint8_t status = 0;                          ///< status byte of the last telegram
  Units units = Units::kCm;                    ///< units the device sent
  bool interlaced = false;                     ///< merged from partial scans
};

/// \brief Assembles complete scans from decoded B0h telegrams.
///
/// Interlaced merging requires the rotations of one scan in raster order
/// (0,2 for 0.5 deg; 0,1,2,3 for 0.25 deg), consecutive if real-time indices
/// are present; anything out of order restarts the merge at the next raster 0.
/// No heap allocation.
class ScanAssembler
{
public:
  /// \param resolution_deg  target resolution for interlaced input: 1.0, 0.5 or 0.25 [deg]
  ///                        (complete scans ignore it and keep the device's resolution)
  explicit ScanAssembler(double resolution_deg = 1.0);

  /// \brief Set the target resolution for interlaced input; restarts any merge.
  /// \param resolution_deg  1.0, 0.5 or 0.25 [deg]
  /// \return false (and no change) for other values
  bool setResolution(double resolution_deg);
  /// \return the target resolution for interlaced input [deg]
  double resolution() const { return resolution_deg_; }

  /// \brief Add one decoded B0h telegram.
  ///
  /// With a 1.0 deg target every raster-0 rotation is a scan; rasters 1-3
  /// are dropped (angle_min stays -pi/2).
  /// \param scan  decoded telegram
  /// \param out   written when a scan completes
  /// \return true if \p out now holds a complete scan; false if more
  ///         rotations are needed or the telegram has an unknown value count
  bool add(const ScanData& scan, AssembledScan* out);

  /// \brief Forget a partially merged scan.
  void reset();

  /// \return telegrams rejected (unknown count, raster/count mismatch)
  uint64_t rejected() const { return rejected_; }
  /// \return merges abandoned because a rotation was missing or out of order
  uint64_t restarts() const { return restarts_; }

private:
  bool addComplete(const ScanData& scan, AssembledScan* out);
  bool addPartial(const ScanData& scan, AssembledScan* out);

  double resolution_deg_ = 1.0;
  int step_ = 4;         // grid slots (0.25 deg) per output value
  int next_raster_ = 0;  // expected raster of the next partial telegram
  bool merging_ = false;
  bool last_index_valid_ = false;
  uint8_t last_scan_index_ = 0;
  uint32_t merged_rotations_ = 0;
  AssembledScan work_;
  uint64_t rejected_ = 0;
  uint64_t restarts_ = 0;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_SCAN_ASSEMBLER_H
