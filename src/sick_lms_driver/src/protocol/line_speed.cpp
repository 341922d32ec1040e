/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/line_speed.h"

namespace sick_lms_driver
{
bool isLmsBaud(int baud) { return speedCodeOfBaud(baud) != 0; }

speed_t speedCodeOfBaud(int baud)
{
  switch (baud)
  {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 500000: return B500000;
    default: return 0;
  }
}

int baudOfSpeedCode(speed_t code)
{
  switch (code)
  {
    case B9600: return 9600;
    case B19200: return 19200;
    case B38400: return 38400;
    case B500000: return 500000;
    default: return 0;
  }
}

}  // namespace sick_lms_driver
