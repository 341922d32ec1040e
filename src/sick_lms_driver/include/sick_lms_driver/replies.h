/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file replies.h
/// \brief Decoders for the LMS->host reply telegrams and REP 117 range mapping.
///
/// Every decoder takes a verified TelegramView (from TelegramDecoder), checks
/// the reply code and the exact length the layout needs, and returns false
/// (leaving the output in an unspecified state) if they do not match.
/// All multi-byte fields are little-endian.
#ifndef SICK_LMS_DRIVER_REPLIES_H
#define SICK_LMS_DRIVER_REPLIES_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sick_lms_driver/telegram.h"

namespace sick_lms_driver
{

/// \brief Measured-value units (count word bits 14-15, config block E, status byte 122).
enum class Units : uint8_t
{
  kCm = 0,  ///< 1 count = 1 cm (LMS211/221/291 default, 80 m mode)
  kMm = 1,  ///< 1 count = 1 mm (LMS200/220 default, 8 m mode)
};

/// \return metres per count for \p units [m]
inline double metresPerCount(Units units) { return units == Units::kMm ? 0.001 : 0.01; }

/// \brief Status byte helpers (last byte of every reply).
struct StatusByte
{
  /// \return error level: 0 none, 1 info, 2 warning, 3 error, 4 fatal
  static uint8_t errorLevel(uint8_t s) { return s & 0x07; }
  /// \return true if bit 6 (implausible measured values) is set
  static bool implausible(uint8_t s) { return (s & 0x40) != 0; }
  /// \return true if bit 7 (pollution of the front window) is set
  static bool pollution(uint8_t s) { return (s & 0x80) != 0; }
  /// \return true if bit 5 (RESTART input high) is set
  static bool restartInput(uint8_t s) { return (s & 0x20) != 0; }
};

/// How far a status byte lets the host trust the unit, in the order of a diagnostic level.
enum class DeviceHealth : uint8_t
{
  kOk = 0,     ///< healthy (level 0/1, no flag)
  kWarn = 1,   ///< usable with care: pollution (bit 7) or a device warning (level 2)
  kError = 2,  ///< not to be used: implausible measured values (bit 6) or level >= 3 (error, fatal)
};

/**
 * The health a status byte reports (protocol listing, status byte: bits 0-2 level,
 * bit 6 implausible measured values, bit 7 pollution). Implausible values mean the
 * ranges of the telegram cannot be trusted, so they weigh as an error; a polluted
 * front window still gives ranges, degraded, so it weighs as a warning. Allocation free.
 * \param status the status byte of a reply or B0h telegram
 * \return kError, kWarn or kOk (the worst condition set)
 */
DeviceHealth statusHealth(uint8_t status);

/**
 * One-line reason for statusHealth(), the worst condition first, e.g.
 * "implausible measured values", "front window polluted", "device reports error level 3";
 * "ok" when healthy. Several conditions are joined with "; ".
 * \param status the status byte
 */
std::string statusSummary(uint8_t status);

// ---------------------------------------------------------------- A0h / 92h / 91h / 90h

/// \brief A0h: result of a 20h operating-mode switch.
struct ModeSwitchReply
{
  uint8_t result = 0xFF;  ///< 00 ok, 01 not possible (wrong password), 02 not possible (LMS fault)
  uint8_t status = 0;     ///< status byte
  /// \return true if the switch succeeded
  bool ok() const { return result == 0; }
};

/// \brief Decode A0h (LEN 3).
bool decodeModeSwitch(const TelegramView& t, ModeSwitchReply* out);

/// \return true if \p t is a 92h "incorrect command" reply
bool isIncorrectCommand(const TelegramView& t);

/// \return true if \p t is a 91h reset confirmation
bool isResetAck(const TelegramView& t);

/// \brief Decode a 90h power-on telegram or a BAh type reply: the ASCII type string.
/// \param out  e.g. "LMS200;S18063;V02.19 " (trailing space kept as sent)
bool decodeTypeString(const TelegramView& t, std::string* out);

// ---------------------------------------------------------------- B0h measured values

/// \brief Largest number of value words one B0h telegram can carry
/// (LEN <= 806 = code + count word + 2N + 2 indices + status).
constexpr std::size_t kMaxValuesPerTelegram = 401;

/// \brief Decoded count word (B0h block A).
struct CountWord
{
  uint16_t raw = 0;          ///< the word as sent
  uint16_t count = 0;        ///< bits 0-9: number of values
  uint8_t raster = 0;        ///< bits 11-12: partial-scan index 0..3 = x.00/x.25/x.50/x.75 deg
  bool partial = false;      ///< bit 13: interlaced partial scan
  Units units = Units::kCm;  ///< bits 14-15 (00 cm, 01 mm)
  bool units_valid = true;   ///< false if bits 14-15 are the reserved 1x
};

/// \brief Split a raw count word into its fields.
CountWord decodeCountWord(uint16_t raw);

/// \brief Number of range bits of a value word for a measuring mode (77h block D).
/// \param measuring_mode  00h..06h, 0Fh (others: 13)
/// \return 13 (8/80 m modes 00h-02h), 14 (16 m: 03h, 04h), 15 (32 m: 05h, 06h), 16 (0Fh)
int rangeBitsForMode(uint8_t measuring_mode);

/// \brief A decoded B0h telegram (fixed storage, no heap).
struct ScanData
{
  CountWord count_word;                                  ///< block A
  std::array<uint16_t, kMaxValuesPerTelegram> raw{};     ///< value words as sent
  std::array<uint16_t, kMaxValuesPerTelegram> counts{};  ///< range part (raw & range mask) [counts]
  std::array<uint8_t, kMaxValuesPerTelegram> flags{};    ///< bits above the range part, shifted down
  std::size_t size = 0;                                  ///< number of values (= count_word.count)
  int range_bits = 13;                                   ///< range bits used to split the words
  bool has_indices = false;                              ///< real-time indices present
  uint8_t scan_index = 0;                                ///< block C: rotation counter mod 256
  uint8_t telegram_index = 0;                            ///< block D: telegram counter mod 256
  uint8_t status = 0;                                    ///< status byte
};

/// \brief Decode B0h.
///
/// Real-time indices are detected from LEN (4 + 2N without, 6 + 2N with);
/// any other LEN, a count above kMaxValuesPerTelegram, or reserved unit bits
/// reject the telegram.
/// \param measuring_mode  77h block D of the unit (00h default: 13 range bits,
///                        flags = bit 13 field A, 14 field B, 15 dazzle)
bool decodeScan(const TelegramView& t, uint8_t measuring_mode, ScanData* out);

/// \brief Special range codes, relative to the range mask M = 2^bits - 1.
enum class RangeCode : uint8_t
{
  kValid,         ///< an ordinary distance
  kBeyondMax,     ///< M-8 (8183 / 0x3FF7 / 32759): value > maximum, no return -> +Inf
  kNoStopSignal,  ///< M   (8191): not valid -> NaN
  kDazzling,      ///< M-1 (8190): dazzling -> NaN
  kOverflow,      ///< M-2 (8189): operation overflow -> NaN
  kSnrTooSmall,   ///< M-4 (8187): signal-to-noise too small -> NaN
  kChannelError,  ///< M-5 (8186): error reading channel 1 -> NaN
  kReserved,      ///< other codes above M-8 -> NaN
};

/// \brief Classify a range count.
/// \param counts      range part of a value word
/// \param range_bits  13, 14, 15 or 16
RangeCode classifyRange(uint16_t counts, int range_bits);

/// \brief REP 117 range in metres.
/// \return counts * metres-per-count for valid codes [m]; +Inf for kBeyondMax;
///         quiet NaN for every invalid code
float rangeToMetres(uint16_t counts, int range_bits, Units units);

/// \brief Inverse of rangeToMetres for encoders (emulator, tests).
/// \return the range in counts; +Inf, or anything at or beyond the largest
///         valid distance, gives the "value > maximum" code (M-8); NaN gives M
///         (no stop signal); negative values give 0
uint16_t metresToRange(float metres, int range_bits, Units units);

/// \brief Build a B0h reply frame (emulator, tests).
/// \param address   unit address (ADR on the wire = 0x80|address)
/// \param words     value words as sent (range + flag bits)
/// \param n         number of values, <= kMaxValuesPerTelegram
/// \param units     count-word unit bits
/// \param partial   count-word bit 13 (interlaced partial scan)
/// \param raster    count-word bits 11-12 (0..3)
/// \param indices   scan index and telegram index bytes, or nullptr for none
/// \param status    status byte
/// \return the frame; size 0 if \p n is too large
Frame encodeScan(uint8_t address, const uint16_t* words, std::size_t n, Units units, bool partial, uint8_t raster,
                 const uint8_t* indices, uint8_t status);

/// \brief Convert a decoded scan to metres (REP 117) into \p out.
/// \param out       at least scan.size floats
void scanToMetres(const ScanData& scan, float* out);

// ---------------------------------------------------------------- B1h status

/// \brief Convert a B1h baud code (0x8001 500k, 0x8019 38400, 0x8033 19200, 0x8067 9600).
/// \return the rate [Bd], or 0 for unknown codes
uint32_t baudCodeToBaud(uint16_t code);
/// \brief Inverse of baudCodeToBaud.
/// \return the code, or 0 for a rate the LMS does not have
uint16_t baudToBaudCode(uint32_t baud);

/// \brief B1h status block (LEN 0x9A: code + 152 data + status); offsets from the B1h byte.
struct StatusReply
{
  std::string software_version;                   ///< 1-7, e.g. "V02.19 "
  uint8_t operating_mode = 0;                     ///< 8, a 20h sub-command (25h, 24h, ...)
  uint8_t device_status = 0;                      ///< 9, > 0 means defective
  std::string serial;                             ///< 10-17 manufacturer/serial code
  uint8_t variant_type = 0;                       ///< 18, 00 standard type 6
  std::array<uint16_t, 8> pollution{};            ///< 19-34 pollution values [counts]
  std::array<uint16_t, 4> ref_pollution{};        ///< 35-42 reference pollution [counts]
  std::array<uint16_t, 8> calib_pollution{};      ///< 43-58
  std::array<uint16_t, 4> calib_ref_pollution{};  ///< 59-66
  uint16_t motor_revolutions = 0;                 ///< 67-68 [us per 1/90 rotation]
  uint8_t measuring_mode = 0;                     ///< 102 (77h block D)
  uint16_t scan_angle_deg = 0;                    ///< 107-108 [deg]
  uint16_t resolution_centideg = 0;               ///< 109-110 [1/100 deg]
  uint8_t restart_mode = 0;                       ///< 111
  uint16_t restart_time = 0;                      ///< 112-113
  uint16_t baud_code = 0;                         ///< 116-117 raw code
  uint32_t baud = 0;                              ///< decoded baud_code [Bd], 0 if unknown
  uint8_t evaluation_number = 0;                  ///< 118
  bool permanent_baud = false;                    ///< 119, the 66h flag
  uint8_t lms_address = 0;                        ///< 120
  uint8_t active_field_set = 0;                   ///< 121
  Units units = Units::kCm;                       ///< 122 (0 cm, 1 mm)
  bool laser_on = false;                          ///< 123
  std::string boot_prom_version;                  ///< 124-130, e.g. "V02.02 "
  uint8_t status = 0;                             ///< status byte
};

/// \brief Length of the B1h data block [bytes] (offsets 1..152).
constexpr std::size_t kStatusDataSize = 152;

/// \brief Decode B1h.
bool decodeStatus(const TelegramView& t, StatusReply* out);

// ---------------------------------------------------------------- BBh variant

/// \brief BBh: result of a 3Bh variant switch.
struct VariantReply
{
  bool ok = false;                   ///< 01 accepted / 00 aborted
  uint16_t angle_deg = 0;            ///< echoed scanning angle [deg]
  uint16_t resolution_centideg = 0;  ///< echoed resolution [1/100 deg]
  uint8_t status = 0;                ///< status byte
};

/// \brief Decode BBh (LEN 7).
bool decodeVariant(const TelegramView& t, VariantReply* out);

// ---------------------------------------------------------------- F4h / F7h configuration

/// \brief Size of the 74h/77h configuration block [bytes].
constexpr std::size_t kConfigSize = 34;

/// \brief The 34-byte configuration block (F4h data, 77h data, F7h echo).
///
/// Kept raw so a read-modify-write leaves every field this library does not
/// interpret untouched; accessors for the fields a driver uses.
struct ConfigBlock
{
  std::array<uint8_t, kConfigSize> raw{};  ///< the block as on the wire

  /// \return A: blanking [cm]
  uint16_t blanking() const { return static_cast<uint16_t>(raw[0] | (raw[1] << 8)); }
  /// \return B low byte: stop threshold (LMS200/220) / peak threshold
  uint8_t stopThreshold() const { return raw[2]; }
  /// \return B high byte: sensitivity (LMS211/221/291: 0 std, 1 medium, 2 low, 3 high)
  uint8_t sensitivity() const { return raw[3]; }
  /// \return C: availability bits (bit0 high availability, bit1 real-time indices, bit2 dazzle no effect)
  uint8_t availability() const { return raw[4]; }
  /// \return true if B0h telegrams carry scan/telegram indices (availability bit 1)
  bool realTimeIndices() const { return (raw[4] & 0x02) != 0; }
  /// \return D: measuring mode (00h 8/80 m with fields+dazzle, 04h 16 m, ...)
  uint8_t measuringMode() const { return raw[5]; }
  /// \return E: measured-value units
  Units units() const { return raw[6] == 1 ? Units::kMm : Units::kCm; }
  /// \return A4: multiple evaluation for dazzle (last word)
  uint16_t dazzleEvaluation() const { return static_cast<uint16_t>(raw[32] | (raw[33] << 8)); }

  /// \brief Set A: blanking [cm].
  void setBlanking(uint16_t cm)
  {
    raw[0] = cm & 0xFF;
    raw[1] = cm >> 8;
  }
  /// \brief Set C: availability bits.
  void setAvailability(uint8_t bits) { raw[4] = bits; }
  /// \brief Set or clear availability bit 1 (real-time indices).
  void setRealTimeIndices(bool on) { raw[4] = on ? (raw[4] | 0x02) : (raw[4] & ~0x02); }
  /// \brief Set D: measuring mode.
  void setMeasuringMode(uint8_t mode) { raw[5] = mode; }
  /// \brief Set E: units.
  void setUnits(Units u) { raw[6] = static_cast<uint8_t>(u); }

  /// \return true if the blocks are byte-identical
  bool operator==(const ConfigBlock& o) const { return raw == o.raw; }
  /// \return true if the blocks differ
  bool operator!=(const ConfigBlock& o) const { return raw != o.raw; }
};

/// \brief Decode F4h (LEN 36).
bool decodeConfig(const TelegramView& t, ConfigBlock* out, uint8_t* status = nullptr);

/// \brief F7h: result of a 77h write.
struct ConfigWriteReply
{
  bool accepted = false;  ///< 01 accepted (echo) / 00 rejected (current config)
  ConfigBlock config;     ///< echoed or current block
  uint8_t status = 0;     ///< status byte
};

/// \brief Decode F7h (LEN 37).
bool decodeConfigWrite(const TelegramView& t, ConfigWriteReply* out);

// ---------------------------------------------------------------- B2h error log

/// \brief One B2h entry.
struct ErrorEntry
{
  uint8_t type = 0;  ///< error type; bit 7 set = no longer relevant
  uint8_t code = 0;  ///< error code (e.g. 0x16 pollution ref channel 1, 0x31 laser power)
  /// \return true if the entry is still relevant (type bit 7 clear)
  bool active() const { return (type & 0x80) == 0; }
};

/// \brief Decode B2h: pairs (type, code).
bool decodeErrorLog(const TelegramView& t, std::vector<ErrorEntry>* out, uint8_t* status = nullptr);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_REPLIES_H
