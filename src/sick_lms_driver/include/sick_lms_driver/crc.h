/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file crc.h
/// \brief The SICK LMS 2xx telegram checksum ("CRC16" of the telegram listing, section 9).
#ifndef SICK_LMS_DRIVER_CRC_H
#define SICK_LMS_DRIVER_CRC_H

#include <cstddef>
#include <cstdint>

namespace sick_lms_driver
{

/// \brief SICK LMS 2xx checksum over \p size bytes.
///
/// Not a table CRC: each step shifts the 16-bit register left by one, XORs
/// 0x8005 if bit 15 fell out, then XORs the word (previous byte << 8 | byte).
/// The register and the previous byte both start at 0.
/// \param data  bytes from STX up to and including the last data byte
///              (requests) or the status byte (replies)
/// \param size  number of bytes
/// \return the checksum; it goes on the wire low byte first
uint16_t crc16(const uint8_t* data, std::size_t size);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_CRC_H
