/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_SCAN_TIMING_H
#define SICK_LMS_DRIVER_SCAN_TIMING_H

#include <cstddef>

namespace sick_lms_driver
{
/// One mirror rotation of the LMS 2xx [s] (75.08 Hz).
constexpr double kRotationPeriod = 0.01332;

/// True if @p a and @p b are the same resolution [deg] (to 1e-6 deg).
bool sameResolution(double a, double b);

/// Mirror rotations per complete scan: 1, 2 or 4 for 1, 0.5 or 0.25 deg (1 for anything else).
int rotationsPerScan(double resolution_deg);

/// Values per complete scan of a variant: angle / resolution + 1 (181 for 180 deg at 1 deg).
int valuesPerScan(int angle_deg, double resolution_deg);

/**
 * True if the driver streams interlaced partial scans (20h 2Ah) for this variant:
 * 180 deg at 0.25 deg only (721 values do not fit one telegram); every other
 * variant is a complete scan (20h 24h).
 */
bool usesInterlaced(int angle_deg, double resolution_deg);

/// Bytes on the wire of a B0h telegram with @p values values and no real-time indices (2N + 10).
std::size_t scanFrameBytes(std::size_t values);

/// Bytes on the wire per B0h telegram the driver receives for a variant (a 181-value rotation if interlaced).
int frameBytes(int angle_deg, double resolution_deg);

/// Time the device spends on one complete scan of @p rotations mirror rotations [s].
double scanTime(int rotations);

/// Time between two beams of a single-rotation (1 deg) scan [s]: a 360 deg rotation per kRotationPeriod.
double beamTime();

/// Native complete-scan rate of the device at @p resolution_deg [Hz] (75.08 Hz / rotations).
double nativeRate(double resolution_deg);

/// Complete-scan rate a line at @p baud [Bd] can carry for a variant [Hz] (baud / (10 * frame bytes)).
double linkRate(int angle_deg, double resolution_deg, int baud);

/// min(nativeRate, linkRate): the scan rate to expect from the device on that line [Hz].
double expectedRate(int angle_deg, double resolution_deg, int baud);

/**
 * Seconds between consecutive B0h telegrams of a streaming unit: the longer of
 * @p rotations mirror rotations and the telegram's wire time at @p baud.
 * @param values values per telegram
 * @param rotations rotations per telegram's scan (1, 2 or 4)
 * @param baud line rate [Bd]
 * @return the stream period [s]
 */
double streamPeriod(std::size_t values, int rotations, double baud);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_SCAN_TIMING_H
