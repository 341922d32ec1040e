/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/scan_assembler.h"

#include <cmath>

namespace sick_lms_driver
{
namespace
{

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

ScanAssembler::ScanAssembler(double resolution_deg)
{
  if (!setResolution(resolution_deg))
    setResolution(1.0);
}

bool ScanAssembler::setResolution(double resolution_deg)
{
  int step = 0;
  if (std::fabs(resolution_deg - 1.0) < 1e-6)
    step = 4;
  else if (std::fabs(resolution_deg - 0.5) < 1e-6)
    step = 2;
  else if (std::fabs(resolution_deg - 0.25) < 1e-6)
    step = 1;
  else
    return false;
  resolution_deg_ = resolution_deg;
  step_ = step;
  reset();
  return true;
}

void ScanAssembler::reset()
{
  merging_ = false;
  next_raster_ = 0;
  last_index_valid_ = false;
  merged_rotations_ = 0;
}

bool ScanAssembler::add(const ScanData& scan, AssembledScan* out)
{
  return scan.count_word.partial ? addPartial(scan, out) : addComplete(scan, out);
}

bool ScanAssembler::addComplete(const ScanData& scan, AssembledScan* out)
{
  double fov = 0.0;
  uint32_t rotations = 1;
  switch (scan.size)
  {
    case 181:
      fov = 180.0;
      rotations = 1;
      break;
    case 361:
      fov = 180.0;
      rotations = 2;
      break;
    case 101:
      fov = 100.0;
      rotations = 1;
      break;
    case 201:
      fov = 100.0;
      rotations = 2;
      break;
    case 401:
      fov = 100.0;
      rotations = 4;
      break;
    default: ++rejected_; return false;
  }
  scanToMetres(scan, out->ranges.data());
  out->size = scan.size;
  out->angle_min = -0.5 * fov * kDegToRad;
  out->angle_increment = fov / static_cast<double>(scan.size - 1) * kDegToRad;
  out->rotations = rotations;
  out->status = scan.status;
  out->units = scan.count_word.units;
  out->interlaced = false;
  return true;
}

bool ScanAssembler::addPartial(const ScanData& scan, AssembledScan* out)
{
  const int raster = scan.count_word.raster;
  const std::size_t expected = raster == 0 ? 181 : 180;
  if (scan.size != expected)
  {
    ++rejected_;
    return false;
  }
  // With real-time indices a skipped rotation is visible; without them we trust the order.
  if (scan.has_indices)
  {
    const bool gap = last_index_valid_ && static_cast<uint8_t>(last_scan_index_ + 1) != scan.scan_index;
    last_scan_index_ = scan.scan_index;
    last_index_valid_ = true;
    if (gap && merging_)
    {
      merging_ = false;
      ++restarts_;
    }
  }
  if (raster % step_ != 0)
    return false;  // a raster the target resolution does not use
  if (raster == 0)
  {
    if (merging_)
      ++restarts_;
    merging_ = true;
    next_raster_ = 0;
    work_.size = static_cast<std::size_t>(720 / step_ + 1);
    work_.angle_min = -M_PI / 2.0;
    work_.angle_increment = 0.25 * step_ * kDegToRad;
    work_.rotations = static_cast<uint32_t>(5 - step_);
    work_.interlaced = true;
    work_.units = scan.count_word.units;
  }
  else if (!merging_ || raster != next_raster_)
  {
    if (merging_)
      ++restarts_;
    merging_ = false;
    return false;
  }
  if (scan.count_word.units != work_.units)
  {
    merging_ = false;
    ++restarts_;
    return false;
  }
  // Grid of 0.25 deg slots: value k of raster r sits at slot 4k + r.
  float metres[kMaxValuesPerTelegram];
  scanToMetres(scan, metres);
  const int per_deg = 4 / step_;
  const int offset = raster / step_;
  for (std::size_t k = 0; k < scan.size; ++k)
    work_.ranges[k * per_deg + offset] = metres[k];
  work_.status = scan.status;
  next_raster_ = raster + step_;
  if (next_raster_ < 4)
    return false;
  merging_ = false;
  next_raster_ = 0;
  *out = work_;
  return true;
}

}  // namespace sick_lms_driver
