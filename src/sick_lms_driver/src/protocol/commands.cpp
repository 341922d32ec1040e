/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/commands.h"

namespace sick_lms_driver
{
namespace
{

Frame request(uint8_t address, std::initializer_list<uint8_t> payload)
{
  return encodeRequest(address, payload.begin(), payload.size());
}

}  // namespace

bool baudToMode(uint32_t baud, uint8_t* mode)
{
  switch (baud)
  {
    case 9600: *mode = kModeBaud9600; return true;
    case 19200: *mode = kModeBaud19200; return true;
    case 38400: *mode = kModeBaud38400; return true;
    case 500000: *mode = kModeBaud500k; return true;
    default: return false;
  }
}

uint32_t modeToBaud(uint8_t mode)
{
  switch (mode)
  {
    case kModeBaud9600: return 9600;
    case kModeBaud19200: return 19200;
    case kModeBaud38400: return 38400;
    case kModeBaud500k: return 500000;
    default: return 0;
  }
}

Frame makeReset(uint8_t address) { return request(address, { kCmdReset }); }

Frame makeInstallationMode(const std::string& password, uint8_t address)
{
  if (password.size() != 8)
    return Frame();
  uint8_t p[10] = { kCmdSwitchMode, kModeInstallation };
  for (std::size_t i = 0; i < 8; ++i)
    p[2 + i] = static_cast<uint8_t>(password[i]);
  return encodeRequest(address, p, sizeof(p));
}

Frame makeSwitchMode(uint8_t mode, uint8_t address)
{
  switch (mode)
  {
    case kModeDiagnostic:
    case kModeMinPerSegment:
    case kModeContinuous:
    case kModeOnRequest:
    case kModePartialScans:
    case kModeBaud38400:
    case kModeBaud19200:
    case kModeBaud9600:
    case kModeBaud500k: return request(address, { kCmdSwitchMode, mode });
    default: return Frame();
  }
}

Frame makeBaudSwitch(uint32_t baud, uint8_t address)
{
  uint8_t mode = 0;
  if (!baudToMode(baud, &mode))
    return Frame();
  return makeSwitchMode(mode, address);
}

Frame makeStartContinuous(uint8_t address) { return makeSwitchMode(kModeContinuous, address); }
Frame makeStopContinuous(uint8_t address) { return makeSwitchMode(kModeOnRequest, address); }
Frame makeStartPartialScans(uint8_t address) { return makeSwitchMode(kModePartialScans, address); }

Frame makeRequestValues(uint8_t what, uint8_t address)
{
  if (what != kValuesFullScan && what != kValuesInterlaced)
    return Frame();
  return request(address, { kCmdRequestValues, what });
}

Frame makeStatusRequest(uint8_t address) { return request(address, { kCmdStatus }); }
Frame makeErrorLogRequest(uint8_t address) { return request(address, { kCmdErrorLog }); }
Frame makeTypeRequest(uint8_t address) { return request(address, { kCmdType }); }
Frame makeConfigRequest(uint8_t address) { return request(address, { kCmdReadConfig }); }

Frame makeVariant(uint16_t angle_deg, uint16_t resolution_centideg, uint8_t address)
{
  const bool angle_ok = angle_deg == 100 || angle_deg == 180;
  const bool res_ok =
      resolution_centideg == 100 || resolution_centideg == 50 || (resolution_centideg == 25 && angle_deg == 100);
  if (!angle_ok || !res_ok)
    return Frame();
  return request(address,
                 { kCmdVariant, static_cast<uint8_t>(angle_deg & 0xFF), static_cast<uint8_t>(angle_deg >> 8),
                   static_cast<uint8_t>(resolution_centideg & 0xFF), static_cast<uint8_t>(resolution_centideg >> 8) });
}

Frame makeConfigWrite(const ConfigBlock& config, uint8_t address)
{
  uint8_t p[1 + kConfigSize];
  p[0] = kCmdWriteConfig;
  for (std::size_t i = 0; i < kConfigSize; ++i)
    p[1 + i] = config.raw[i];
  return encodeRequest(address, p, sizeof(p));
}

}  // namespace sick_lms_driver
