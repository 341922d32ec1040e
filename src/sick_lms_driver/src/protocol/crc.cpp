/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/crc.h"

namespace sick_lms_driver
{

uint16_t crc16(const uint8_t* data, std::size_t size)
{
  constexpr uint16_t kPolynomial = 0x8005;
  uint16_t crc = 0;
  uint8_t prev = 0;
  for (std::size_t i = 0; i < size; ++i)
  {
    const uint8_t b = data[i];
    // Shift; XOR the polynomial if bit 15 fell out (branch-free mask).
    const uint16_t mask = static_cast<uint16_t>(-static_cast<int>(crc >> 15));
    crc = static_cast<uint16_t>((crc << 1) ^ (mask & kPolynomial));
    // SICK pairs the previous byte (high) with the current one (low).
    crc ^= static_cast<uint16_t>((prev << 8) | b);
    prev = b;
  }
  return crc;
}

}  // namespace sick_lms_driver
