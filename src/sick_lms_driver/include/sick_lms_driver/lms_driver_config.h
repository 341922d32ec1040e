/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LMS_DRIVER_CONFIG_H
#define SICK_LMS_DRIVER_LMS_DRIVER_CONFIG_H

#include <string>

#include "sick_lms_driver/replies.h"

namespace sick_lms_driver
{
/// Settings of one LMS 2xx on one serial port.
struct LmsDriverConfig
{
  std::string port = "/dev/ttyUSB0";  ///< serial device path
  int baud = 38400;                   ///< desired line rate [Bd]: 9600, 19200, 38400 or 500000
  int angle = 180;                    ///< scanning angle [deg]: 100 or 180
  double resolution = 1.0;            ///< angular resolution [deg]: 1.0, 0.5 or 0.25
  Units units = Units::kCm;           ///< range units on the wire (cm: 81.83 m, mm: 8.183 m)
  int address = 0;                    ///< unit address 0..127 (0 = default)
  double ack_timeout = 0.1;           ///< wait for ACK/NAK [s] (listing: <= 60 ms, plus USB latency)
  double reply_timeout = 1.0;         ///< default wait for a framed reply [s]
  double mode_timeout = 3.0;          ///< wait for A0h after an operating-mode change [s]
  double config_timeout = 15.0;       ///< wait for F7h after a 77h EEPROM write [s]
  int retries = 3;                    ///< tries per request (after NAK, missing ACK or timeout)
  int baud_attempts = 3;              ///< failed switches to a rate before the next lower one (BaudFallback)
  double backoff_min = 0.1;           ///< first pause before reconnecting [s]
  double backoff_max = 0.5;           ///< longest pause before reconnecting [s]
  double stall_min = 0.5;             ///< a stream is stalled after max(stall_min, 5 periods) [s]
};

/**
 * Checks a configuration.
 * @return the name of the first bad setting ("port", "baud", "angle", "resolution",
 *         "address", "timeouts", "retries", "baud_attempts"), with the reason after a colon; empty if all are valid
 */
std::string validateConfig(const LmsDriverConfig& config);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LMS_DRIVER_CONFIG_H
