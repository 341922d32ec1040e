/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file commands.h
/// \brief Builders for the host->LMS request telegrams a driver needs.
///
/// Every builder returns a complete frame (STX .. CRC) for unit address
/// \p address (default 0). A frame of size 0 means the arguments were invalid.
#ifndef SICK_LMS_DRIVER_COMMANDS_H
#define SICK_LMS_DRIVER_COMMANDS_H

#include <cstdint>
#include <string>

#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{

/// \brief Request command codes (the reply code is the command + 0x80, except 10h).
enum Command : uint8_t
{
  kCmdReset = 0x10,          ///< 10h init & reset -> 91h, then 90h after the reset
  kCmdSwitchMode = 0x20,     ///< 20h switch operating mode -> A0h
  kCmdRequestValues = 0x30,  ///< 30h request measured values -> B0h
  kCmdStatus = 0x31,         ///< 31h status -> B1h
  kCmdErrorLog = 0x32,       ///< 32h error/test messages -> B2h
  kCmdType = 0x3A,           ///< 3Ah type string -> BAh
  kCmdVariant = 0x3B,        ///< 3Bh set variant (angle, resolution) -> BBh
  kCmdPermanentBaud = 0x66,  ///< 66h permanent baud (never sent by the driver) -> E6h
  kCmdReadConfig = 0x74,     ///< 74h read configuration -> F4h
  kCmdWriteConfig = 0x77,    ///< 77h write configuration (installation mode) -> F7h
};

/// \brief Reply codes.
enum Reply : uint8_t
{
  kReplyPowerOn = 0x90,        ///< 90h power-on / ready after reset (type string)
  kReplyResetAck = 0x91,       ///< 91h reset confirmation
  kReplyIncorrect = 0x92,      ///< 92h incorrect command / sub-command
  kReplySwitchMode = 0xA0,     ///< A0h operating-mode switch result
  kReplyValues = 0xB0,         ///< B0h measured values
  kReplyStatus = 0xB1,         ///< B1h status block
  kReplyErrorLog = 0xB2,       ///< B2h error/test log
  kReplyType = 0xBA,           ///< BAh type string
  kReplyVariant = 0xBB,        ///< BBh variant switch result
  kReplyPermanentBaud = 0xE6,  ///< E6h permanent baud result
  kReplyConfig = 0xF4,         ///< F4h configuration block
  kReplyWriteConfig = 0xF7,    ///< F7h configuration write result
};

/// \brief 20h sub-commands (operating modes).
enum OperatingMode : uint8_t
{
  kModeInstallation = 0x00,   ///< installation mode (8-byte password follows)
  kModeDiagnostic = 0x10,     ///< diagnostic mode
  kModeMinPerSegment = 0x20,  ///< minimum per segment, continuous
  kModeContinuous = 0x24,     ///< all values continuously (B0h stream)
  kModeOnRequest = 0x25,      ///< values only on request (power-on default; stops streaming)
  kModePartialScans = 0x2A,   ///< interlaced partial scans, one rotation per telegram
  kModeTestPassword = 0x30,   ///< test password (8-byte password follows)
  kModeBaud38400 = 0x40,      ///< switch to 38400 Bd
  kModeBaud19200 = 0x41,      ///< switch to 19200 Bd
  kModeBaud9600 = 0x42,       ///< switch to 9600 Bd
  kModeBaud500k = 0x48,       ///< switch to 500000 Bd (RS-422 only)
};

/// \brief 30h parameter bytes.
enum ValuesRequest : uint8_t
{
  kValuesFullScan = 0x01,    ///< all values of one scan
  kValuesInterlaced = 0x08,  ///< the partial scan currently being measured (181/180 values)
};

/// \brief Default installation-mode password.
constexpr const char* kDefaultPassword = "SICK_LMS";

/// \brief 20h sub-command that switches to \p baud.
/// \param baud  9600, 19200, 38400 or 500000 [Bd]
/// \param mode  out: the sub-command
/// \return false if \p baud is not an LMS rate
bool baudToMode(uint32_t baud, uint8_t* mode);

/// \brief Baud rate selected by a 20h sub-command.
/// \return the rate [Bd], or 0 if \p mode is not a baud sub-command
uint32_t modeToBaud(uint8_t mode);

/// \brief 10h init & reset.
Frame makeReset(uint8_t address = 0);

/// \brief 20h 00h + password: enter installation mode (needed before 77h).
/// \param password  exactly 8 ASCII characters (default "SICK_LMS"); otherwise an empty frame
Frame makeInstallationMode(const std::string& password = kDefaultPassword, uint8_t address = 0);

/// \brief 20h with a sub-command that takes no data (24h, 25h, 2Ah, 10h, 20h, 40h/41h/42h/48h).
/// \param mode  the sub-command; 00h/30h (need a password) give an empty frame
Frame makeSwitchMode(uint8_t mode, uint8_t address = 0);

/// \brief 20h 40h/41h/42h/48h: switch baud rate. The A0h reply comes at the old rate.
/// \param baud  9600, 19200, 38400 or 500000 [Bd]; otherwise an empty frame
Frame makeBaudSwitch(uint32_t baud, uint8_t address = 0);

/// \brief 20h 24h: stream all values continuously (B0h).
Frame makeStartContinuous(uint8_t address = 0);

/// \brief 20h 25h: values on request only (stops the stream).
Frame makeStopContinuous(uint8_t address = 0);

/// \brief 20h 2Ah: stream interlaced partial scans (one rotation per B0h).
Frame makeStartPartialScans(uint8_t address = 0);

/// \brief 30h: request measured values.
/// \param what  kValuesFullScan (01h) or kValuesInterlaced (08h); others give an empty frame
Frame makeRequestValues(uint8_t what = kValuesFullScan, uint8_t address = 0);

/// \brief 31h: request the status block (B1h).
Frame makeStatusRequest(uint8_t address = 0);

/// \brief 32h: request the error/test log (B2h).
Frame makeErrorLogRequest(uint8_t address = 0);

/// \brief 3Ah: request the type string (BAh).
Frame makeTypeRequest(uint8_t address = 0);

/// \brief 3Bh: set the variant.
/// \param angle_deg           scanning angle: 100 or 180 [deg]
/// \param resolution_centideg angular resolution: 100, 50 or 25 [1/100 deg]
/// \return empty frame for other values (0.25 deg only with 100 deg)
Frame makeVariant(uint16_t angle_deg, uint16_t resolution_centideg, uint8_t address = 0);

/// \brief 74h: read the configuration block (F4h).
Frame makeConfigRequest(uint8_t address = 0);

/// \brief 77h: write the configuration block (needs installation mode; answered by F7h).
/// \param config  the full 34-byte block, usually the F4h block with fields changed
Frame makeConfigWrite(const ConfigBlock& config, uint8_t address = 0);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_COMMANDS_H
