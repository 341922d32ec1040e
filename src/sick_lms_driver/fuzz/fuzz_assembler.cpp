/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// libFuzzer harness: the scan assembler on sequences of B0h telegrams that
// the decoder accepts (complete and interlaced, any value count, raster,
// units, real-time indices and measuring mode, in any order, with target
// resolution changes in between). Each record is encoded with encodeScan and
// decoded with decodeScan, so the assembler sees what the driver would give
// it. A completed scan must have the shape its kind promises, and an
// interlaced one must hold the values of the rotations it was merged from.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/telegram.h"

#include "fuzz_check.h"

using namespace sick_lms_driver;

namespace
{

bool near(double a, double b) { return std::fabs(a - b) < 1e-9; }

/// Same float, NaN equal to NaN.
bool same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

const double kResolutions[3] = { 1.0, 0.5, 0.25 };

/// One assembler and what the harness remembers of the merge it is in.
struct Lane
{
  ScanAssembler assembler;
  float raster0[kMaxValuesPerTelegram];  // metres of the last accepted raster-0 telegram
  bool have_raster0 = false;
  uint64_t rejected = 0;
  uint64_t restarts = 0;
};

void checkScan(const Lane& lane, const ScanData& s, const float* metres, const AssembledScan& out)
{
  check(out.size > 0 && out.size <= kMaxScanValues);
  check(out.status == s.status);
  for (std::size_t i = 0; i < out.size; ++i)
  {
    const float r = out.ranges[i];
    check(std::isnan(r) || r == INFINITY || (r >= 0.0f && r < 700.0f));
  }
  const double last = out.angle_min + static_cast<double>(out.size - 1) * out.angle_increment;
  check(near(last, -out.angle_min));
  if (!out.interlaced)
  {
    check(!s.count_word.partial);
    check(out.size == s.size);
    check(out.rotations == 1 || out.rotations == 2 || out.rotations == 4);
    for (std::size_t i = 0; i < out.size; ++i)
      check(same(out.ranges[i], metres[i]));
    return;
  }
  check(s.count_word.partial);
  const int step = static_cast<int>(std::lround(lane.assembler.resolution() / 0.25));
  const std::size_t per_deg = static_cast<std::size_t>(4 / step);
  check(out.size == static_cast<std::size_t>(720 / step + 1));
  check(out.rotations == static_cast<uint32_t>(5 - step));
  check(near(out.angle_min, -M_PI / 2.0));
  // The merge started at the last raster-0 telegram and ends with this one.
  check(lane.have_raster0);
  for (std::size_t k = 0; k < 181; ++k)
    check(same(out.ranges[k * per_deg], lane.raster0[k]));
  for (std::size_t k = 0; k < s.size; ++k)
    check(same(out.ranges[k * per_deg + per_deg - 1], metres[k]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  Lane lanes[3] = { { ScanAssembler(1.0) }, { ScanAssembler(0.5) }, { ScanAssembler(0.25) } };
  std::size_t off = 0;
  auto next = [&]() -> uint8_t { return off < size ? data[off++] : 0; };
  const std::size_t counts[8] = { 181, 361, 101, 201, 401, 180, 181, 180 };
  const uint8_t modes[4] = { 0x00, 0x04, 0x05, 0x0F };
  while (off < size)
  {
    // h: bit 0 partial, bits 1-2 raster, bit 3 mm, bit 4 indices, bits 5-7 count class
    const uint8_t h = next();
    const uint8_t c = next();
    if ((h >> 5) == 7)
    {
      // Change a lane's target resolution to one of the legal ones or a bad one.
      Lane& lane = lanes[c % 3];
      const double before = lane.assembler.resolution();
      const double bad[8] = { 0.0, -0.5, 0.3, 0.75, 2.0, NAN, INFINITY, 0.251 };
      const double want = (c & 4) ? kResolutions[(c >> 3) % 3] : bad[(c >> 3) & 7];
      const bool ok = lane.assembler.setResolution(want);
      check(ok == ((c & 4) != 0));
      check(lane.assembler.resolution() == (ok ? want : before));
      continue;
    }
    std::size_t n = (h >> 5) < 4 ? counts[((h >> 5) << 1 | (c & 1)) & 7] : c | ((next() & 3u) << 8);
    if (n > kMaxValuesPerTelegram)
      n = kMaxValuesPerTelegram;
    const uint8_t mode = modes[(c >> 1) & 3];
    const uint8_t seed = next();
    const uint8_t idx[2] = { next(), static_cast<uint8_t>(off) };
    // Value words from a small generator seeded per record (all range codes reachable).
    uint16_t words[kMaxValuesPerTelegram];
    uint32_t x = 0x9E3779B9u * (seed + 1u);
    for (std::size_t i = 0; i < n; ++i)
    {
      x = x * 1664525u + 1013904223u;
      words[i] = static_cast<uint16_t>(x >> 16);
      if (seed & 1)
        words[i] &= 0x1FFF;
    }
    const Units units = (h & 8) ? Units::kMm : Units::kCm;
    const bool partial = (h & 1) != 0;
    const uint8_t raster = (h >> 1) & 3;
    const Frame f = encodeScan(0, words, n, units, partial, raster, (h & 16) ? idx : nullptr, 0x10);
    if (f.size == 0)
      continue;
    const TelegramView view(f.data(), f.size, true);
    ScanData s;
    if (!decodeScan(view, mode, &s))
      continue;
    check(s.size == n);
    check(s.count_word.partial == partial && s.count_word.raster == raster);
    float metres[kMaxValuesPerTelegram];
    scanToMetres(s, metres);
    for (Lane& lane : lanes)
    {
      const int step = static_cast<int>(std::lround(lane.assembler.resolution() / 0.25));
      const bool accepted_raster0 = partial && raster == 0 && n == 181;
      AssembledScan out;
      const bool done = lane.assembler.add(s, &out);
      if (accepted_raster0)
      {
        std::copy(metres, metres + 181, lane.raster0);
        lane.have_raster0 = true;
      }
      if (done)
      {
        checkScan(lane, s, metres, out);
        check(!partial || raster == 4 - step);
      }
      check(lane.assembler.rejected() >= lane.rejected && lane.assembler.restarts() >= lane.restarts);
      check(lane.assembler.rejected() <= lane.rejected + 1);
      lane.rejected = lane.assembler.rejected();
      lane.restarts = lane.assembler.restarts();
    }
  }
  return 0;
}
