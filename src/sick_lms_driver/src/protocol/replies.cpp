/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/replies.h"

#include <cmath>
#include <limits>

#include "sick_lms_driver/commands.h"

namespace sick_lms_driver
{
namespace
{

inline uint16_t word(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

bool is(const TelegramView& t, uint8_t code, std::size_t data_size)
{
  return t.valid() && t.isReply() && t.command() == code && t.dataSize() == data_size;
}

}  // namespace

DeviceHealth statusHealth(uint8_t s)
{
  if (StatusByte::implausible(s) || StatusByte::errorLevel(s) >= 3)
    return DeviceHealth::kError;
  if (StatusByte::pollution(s) || StatusByte::errorLevel(s) == 2)
    return DeviceHealth::kWarn;
  return DeviceHealth::kOk;
}

std::string statusSummary(uint8_t s)
{
  std::string out;
  auto add = [&out](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  if (StatusByte::implausible(s))
    add("implausible measured values");
  if (StatusByte::errorLevel(s) >= 3)
    add("device reports error level " + std::to_string(StatusByte::errorLevel(s)));
  if (StatusByte::pollution(s))
    add("front window polluted");
  if (StatusByte::errorLevel(s) == 2)
    add("device warning");
  return out.empty() ? std::string("ok") : out;
}

bool decodeModeSwitch(const TelegramView& t, ModeSwitchReply* out)
{
  if (!is(t, kReplySwitchMode, 1))
    return false;
  out->result = t.data()[0];
  out->status = t.status();
  return true;
}

bool isIncorrectCommand(const TelegramView& t) { return t.valid() && t.isReply() && t.command() == kReplyIncorrect; }

bool isResetAck(const TelegramView& t) { return t.valid() && t.isReply() && t.command() == kReplyResetAck; }

bool decodeTypeString(const TelegramView& t, std::string* out)
{
  if (!t.valid() || !t.isReply() || (t.command() != kReplyType && t.command() != kReplyPowerOn))
    return false;
  out->assign(reinterpret_cast<const char*>(t.data()), t.dataSize());
  return true;
}

CountWord decodeCountWord(uint16_t raw)
{
  CountWord c;
  c.raw = raw;
  c.count = raw & 0x03FF;
  c.raster = static_cast<uint8_t>((raw >> 11) & 0x03);
  c.partial = (raw & 0x2000) != 0;
  const uint8_t u = static_cast<uint8_t>(raw >> 14);
  c.units = u == 1 ? Units::kMm : Units::kCm;
  c.units_valid = u < 2;
  return c;
}

int rangeBitsForMode(uint8_t measuring_mode)
{
  switch (measuring_mode)
  {
    case 0x03:
    case 0x04: return 14;
    case 0x05:
    case 0x06: return 15;
    case 0x0F: return 16;
    default: return 13;
  }
}

bool decodeScan(const TelegramView& t, uint8_t measuring_mode, ScanData* out)
{
  if (!t.valid() || !t.isReply() || t.command() != kReplyValues || t.dataSize() < 2)
    return false;
  const uint8_t* d = t.data();
  const CountWord cw = decodeCountWord(word(d));
  if (!cw.units_valid || cw.count > kMaxValuesPerTelegram)
    return false;
  const std::size_t plain = 2 + 2 * static_cast<std::size_t>(cw.count);
  if (t.dataSize() == plain)
    out->has_indices = false;
  else if (t.dataSize() == plain + 2)
    out->has_indices = true;
  else
    return false;
  out->count_word = cw;
  out->size = cw.count;
  const int bits = rangeBitsForMode(measuring_mode);
  out->range_bits = bits;
  const uint32_t mask = (1u << bits) - 1u;
  const uint8_t* v = d + 2;
  for (std::size_t i = 0; i < cw.count; ++i)
  {
    const uint16_t w = word(v + 2 * i);
    out->raw[i] = w;
    out->counts[i] = static_cast<uint16_t>(w & mask);
    out->flags[i] = static_cast<uint8_t>(static_cast<uint32_t>(w) >> bits);
  }
  if (out->has_indices)
  {
    out->scan_index = v[2 * cw.count];
    out->telegram_index = v[2 * cw.count + 1];
  }
  else
  {
    out->scan_index = out->telegram_index = 0;
  }
  out->status = t.status();
  return true;
}

RangeCode classifyRange(uint16_t counts, int range_bits)
{
  const uint32_t m = (range_bits >= 16) ? 0xFFFFu : ((1u << range_bits) - 1u);
  if (counts < m - 8)
    return RangeCode::kValid;
  switch (m - counts)
  {
    case 8: return RangeCode::kBeyondMax;
    case 0: return RangeCode::kNoStopSignal;
    case 1: return RangeCode::kDazzling;
    case 2: return RangeCode::kOverflow;
    case 4: return RangeCode::kSnrTooSmall;
    case 5: return RangeCode::kChannelError;
    default: return RangeCode::kReserved;
  }
}

float rangeToMetres(uint16_t counts, int range_bits, Units units)
{
  switch (classifyRange(counts, range_bits))
  {
    case RangeCode::kValid: return static_cast<float>(counts * metresPerCount(units));
    case RangeCode::kBeyondMax: return std::numeric_limits<float>::infinity();
    default: return std::numeric_limits<float>::quiet_NaN();
  }
}

void scanToMetres(const ScanData& scan, float* out)
{
  const float scale = static_cast<float>(metresPerCount(scan.count_word.units));
  const uint32_t m = (scan.range_bits >= 16) ? 0xFFFFu : ((1u << scan.range_bits) - 1u);
  const uint32_t first_special = m - 8;
  for (std::size_t i = 0; i < scan.size; ++i)
  {
    const uint16_t c = scan.counts[i];
    // Fast path: ordinary distances are below every special code.
    out[i] =
        c < first_special ? static_cast<float>(c) * scale : rangeToMetres(c, scan.range_bits, scan.count_word.units);
  }
}

uint16_t metresToRange(float metres, int range_bits, Units units)
{
  const uint32_t m = (range_bits >= 16) ? 0xFFFFu : ((1u << range_bits) - 1u);
  if (std::isnan(metres))
    return static_cast<uint16_t>(m);
  if (metres <= 0.0f)
    return 0;
  const double counts = std::round(static_cast<double>(metres) / metresPerCount(units));
  if (counts >= static_cast<double>(m - 8))
    return static_cast<uint16_t>(m - 8);
  return static_cast<uint16_t>(counts);
}

Frame encodeScan(uint8_t address, const uint16_t* words, std::size_t n, Units units, bool partial, uint8_t raster,
                 const uint8_t* indices, uint8_t status)
{
  if (n > kMaxValuesPerTelegram)
    return Frame();
  uint8_t p[1 + 2 + 2 * kMaxValuesPerTelegram + 2];
  std::size_t k = 0;
  const uint16_t cw = static_cast<uint16_t>(n | ((raster & 0x03) << 11) | (partial ? 0x2000 : 0) |
                                            (static_cast<uint16_t>(units) << 14));
  p[k++] = kReplyValues;
  p[k++] = static_cast<uint8_t>(cw & 0xFF);
  p[k++] = static_cast<uint8_t>(cw >> 8);
  for (std::size_t i = 0; i < n; ++i)
  {
    p[k++] = static_cast<uint8_t>(words[i] & 0xFF);
    p[k++] = static_cast<uint8_t>(words[i] >> 8);
  }
  if (indices != nullptr)
  {
    p[k++] = indices[0];
    p[k++] = indices[1];
  }
  return encodeReply(address, p, k, status);
}

uint32_t baudCodeToBaud(uint16_t code)
{
  switch (code)
  {
    case 0x8001: return 500000;
    case 0x8019: return 38400;
    case 0x8033: return 19200;
    case 0x8067: return 9600;
    default: return 0;
  }
}

uint16_t baudToBaudCode(uint32_t baud)
{
  switch (baud)
  {
    case 500000: return 0x8001;
    case 38400: return 0x8019;
    case 19200: return 0x8033;
    case 9600: return 0x8067;
    default: return 0;
  }
}

bool decodeStatus(const TelegramView& t, StatusReply* out)
{
  if (!is(t, kReplyStatus, kStatusDataSize))
    return false;
  // Offsets below count from the B1h byte (= 0), as in the telegram listing.
  const uint8_t* s = t.data() - 1;
  out->software_version.assign(reinterpret_cast<const char*>(s + 1), 7);
  out->operating_mode = s[8];
  out->device_status = s[9];
  out->serial.assign(reinterpret_cast<const char*>(s + 10), 8);
  out->variant_type = s[18];
  for (std::size_t i = 0; i < 8; ++i)
    out->pollution[i] = word(s + 19 + 2 * i);
  for (std::size_t i = 0; i < 4; ++i)
    out->ref_pollution[i] = word(s + 35 + 2 * i);
  for (std::size_t i = 0; i < 8; ++i)
    out->calib_pollution[i] = word(s + 43 + 2 * i);
  for (std::size_t i = 0; i < 4; ++i)
    out->calib_ref_pollution[i] = word(s + 59 + 2 * i);
  out->motor_revolutions = word(s + 67);
  out->measuring_mode = s[102];
  out->scan_angle_deg = word(s + 107);
  out->resolution_centideg = word(s + 109);
  out->restart_mode = s[111];
  out->restart_time = word(s + 112);
  out->baud_code = word(s + 116);
  out->baud = baudCodeToBaud(out->baud_code);
  out->evaluation_number = s[118];
  out->permanent_baud = s[119] != 0;
  out->lms_address = s[120];
  out->active_field_set = s[121];
  out->units = s[122] == 1 ? Units::kMm : Units::kCm;
  out->laser_on = s[123] != 0;
  out->boot_prom_version.assign(reinterpret_cast<const char*>(s + 124), 7);
  out->status = t.status();
  return true;
}

bool decodeVariant(const TelegramView& t, VariantReply* out)
{
  if (!is(t, kReplyVariant, 5))
    return false;
  const uint8_t* d = t.data();
  out->ok = d[0] == 0x01;
  out->angle_deg = word(d + 1);
  out->resolution_centideg = word(d + 3);
  out->status = t.status();
  return true;
}

bool decodeConfig(const TelegramView& t, ConfigBlock* out, uint8_t* status)
{
  if (!is(t, kReplyConfig, kConfigSize))
    return false;
  for (std::size_t i = 0; i < kConfigSize; ++i)
    out->raw[i] = t.data()[i];
  if (status != nullptr)
    *status = t.status();
  return true;
}

bool decodeConfigWrite(const TelegramView& t, ConfigWriteReply* out)
{
  if (!is(t, kReplyWriteConfig, kConfigSize + 1))
    return false;
  out->accepted = t.data()[0] == 0x01;
  for (std::size_t i = 0; i < kConfigSize; ++i)
    out->config.raw[i] = t.data()[1 + i];
  out->status = t.status();
  return true;
}

bool decodeErrorLog(const TelegramView& t, std::vector<ErrorEntry>* out, uint8_t* status)
{
  if (!t.valid() || !t.isReply() || t.command() != kReplyErrorLog || (t.dataSize() % 2) != 0)
    return false;
  out->clear();
  for (std::size_t i = 0; i + 1 < t.dataSize(); i += 2)
    out->push_back(ErrorEntry{ t.data()[i], t.data()[i + 1] });
  if (status != nullptr)
    *status = t.status();
  return true;
}

}  // namespace sick_lms_driver
