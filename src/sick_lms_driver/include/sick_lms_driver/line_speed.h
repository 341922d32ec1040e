/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LINE_SPEED_H
#define SICK_LMS_DRIVER_LINE_SPEED_H

#include <array>

#include <termios.h>

namespace sick_lms_driver
{
/// The line rates an LMS 2xx speaks [Bd], in the order the driver probes them after the desired one.
constexpr std::array<int, 4> kLmsBauds = { 9600, 19200, 38400, 500000 };

/// Seconds one 8N1 byte (10 bits) takes on a line at @p baud [Bd] [s].
constexpr double byteTime(double baud) { return 10.0 / baud; }

/// True for 9600, 19200, 38400 and 500000 Bd.
bool isLmsBaud(int baud);

/**
 * @brief Termios speed code of an LMS line rate.
 * @param baud 9600, 19200, 38400 or 500000 [Bd]
 * @return B9600, B19200, B38400 or B500000; 0 for any other rate
 */
speed_t speedCodeOfBaud(int baud);

/**
 * @brief Line rate of a termios speed code.
 * @param code B9600, B19200, B38400 or B500000.
 * @return the rate in Bd, or 0 for any other code.
 */
int baudOfSpeedCode(speed_t code);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LINE_SPEED_H
