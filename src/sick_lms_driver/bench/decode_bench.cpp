/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// B0h stream decode throughput: streaming decoder + B0h decode + REP 117
// mapping to metres, over a stream of 180 deg / 0.5 deg telegrams in mm.
// Prints "lms_decode_mb_per_s <v> MB/s" and "lms_decode_vs_500k_line_rate <r> x".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"

using namespace sick_lms_driver;

int main()
{
  // About 4 MB of telegrams with a few special codes, like an outdoor scan.
  std::mt19937 rng(42);
  std::vector<uint8_t> stream;
  uint16_t words[361];
  while (stream.size() < (4u << 20))
  {
    for (int i = 0; i < 361; ++i)
    {
      const uint32_t r = rng() % 100;
      words[i] = r < 3 ? 8183 : r < 4 ? 8191 : static_cast<uint16_t>(200 + rng() % 7000);
    }
    const Frame f = encodeScan(0, words, 361, Units::kMm, false, 0, nullptr, 0x10);
    stream.insert(stream.end(), f.bytes.begin(), f.bytes.begin() + f.size);
  }
  const std::size_t chunk = 4096;  // a typical read() from the serial port
  TelegramDecoder dec(DecoderRole::kHost);
  ScanData scan;
  float metres[kMaxValuesPerTelegram];
  double best = 1e9;
  double checksum = 0.0;
  uint64_t telegrams = 0;
  for (int rep = 0; rep < 7; ++rep)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t off = 0; off < stream.size(); off += chunk)
    {
      const std::size_t n = std::min(chunk, stream.size() - off);
      dec.feedAll(stream.data() + off, n,
                  [&](DecodeEvent ev, const TelegramView& t)
                  {
                    if (ev != DecodeEvent::kTelegram || !decodeScan(t, 0x00, &scan))
                      return;
                    scanToMetres(scan, metres);
                    if (std::isfinite(metres[180]))
                      checksum += metres[180];
                    ++telegrams;
                  });
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt);
  }
  const double mb_per_s = static_cast<double>(stream.size()) / best / 1e6;
  std::fprintf(stderr, "%zu bytes, %llu telegrams decoded, crc errors %llu, checksum %.1f, best %.4f s\n",
               stream.size(), static_cast<unsigned long long>(telegrams),
               static_cast<unsigned long long>(dec.stats().crc_errors), checksum, best);
  if (dec.stats().crc_errors != 0 || telegrams == 0)
    return 1;
  std::printf("lms_decode_mb_per_s %.1f MB/s\n", mb_per_s);
  // 500 kBd with 10 bits per byte carries 50 kB/s.
  std::printf("lms_decode_vs_500k_line_rate %.0f x\n", mb_per_s * 1e6 / 50000.0);
  return 0;
}
