/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/scan_timing.h"

#include <algorithm>
#include <cmath>

#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{
namespace
{
// Values of one interlaced rotation telegram at raster 0 (180 deg in 1 deg steps).
constexpr std::size_t kInterlacedValues = 181;
}  // namespace

bool sameResolution(double a, double b) { return std::fabs(a - b) < 1e-6; }

int rotationsPerScan(double resolution_deg)
{
  if (sameResolution(resolution_deg, 0.25))
    return 4;
  if (sameResolution(resolution_deg, 0.5))
    return 2;
  return 1;
}

int valuesPerScan(int angle_deg, double resolution_deg)
{
  return static_cast<int>(std::lround(angle_deg / resolution_deg)) + 1;
}

bool usesInterlaced(int angle_deg, double resolution_deg)
{
  // 180 deg at 0.25 deg does not exist as a complete scan (721 values > one telegram), so it
  // is merged from the four interlaced rotations. 180 deg at 0.5 deg is a complete scan:
  // interlaced output cycles through all four rasters, so merging the 0.00 and 0.50 rasters
  // would give one scan per four rotations instead of the device's one per two.
  return angle_deg == 180 && rotationsPerScan(resolution_deg) == 4;
}

std::size_t scanFrameBytes(std::size_t values)
{
  // Frame overhead, command byte, count word and status byte around 2 bytes per value.
  return kFrameOverhead + 4 + 2 * values;
}

int frameBytes(int angle_deg, double resolution_deg)
{
  const std::size_t values = usesInterlaced(angle_deg, resolution_deg)
                                 ? kInterlacedValues
                                 : static_cast<std::size_t>(valuesPerScan(angle_deg, resolution_deg));
  return static_cast<int>(scanFrameBytes(values));
}

double scanTime(int rotations) { return rotations * kRotationPeriod; }

double beamTime() { return kRotationPeriod / 360.0; }

double nativeRate(double resolution_deg) { return 1.0 / scanTime(rotationsPerScan(resolution_deg)); }

double linkRate(int angle_deg, double resolution_deg, int baud)
{
  const double telegrams = 1.0 / (frameBytes(angle_deg, resolution_deg) * byteTime(baud));
  // Interlaced: one telegram per rotation, and a scan needs all of its rotations.
  return usesInterlaced(angle_deg, resolution_deg) ? telegrams / rotationsPerScan(resolution_deg) : telegrams;
}

double expectedRate(int angle_deg, double resolution_deg, int baud)
{
  return std::min(nativeRate(resolution_deg), linkRate(angle_deg, resolution_deg, baud));
}

double streamPeriod(std::size_t values, int rotations, double baud)
{
  return std::max(scanTime(rotations), static_cast<double>(scanFrameBytes(values)) * byteTime(baud));
}

}  // namespace sick_lms_driver
