/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Codec tests on recorded real-device telegrams, on corrupted streams and on
// scan assembly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/crc.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/telegram.h"

using namespace sick_lms_driver;

namespace
{

using Bytes = std::vector<uint8_t>;

std::vector<Bytes> loadHexLines(const std::string& path)
{
  std::vector<Bytes> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream ss(line);
    Bytes b;
    std::string tok;
    while (ss >> tok)
      b.push_back(static_cast<uint8_t>(std::stoul(tok, nullptr, 16)));
    if (!b.empty())
      out.push_back(b);
  }
  return out;
}

std::vector<Bytes> corpus() { return loadHexLines(std::string(SICK_LMS_TEST_DATA) + "/realdevice-corpus.hex"); }

struct Collected
{
  std::vector<Bytes> telegrams;
  int acks = 0;
  int naks = 0;
  int crc_events = 0;
};

void collect(TelegramDecoder& dec, const uint8_t* p, std::size_t n, Collected* c)
{
  dec.feedAll(p, n,
              [&](DecodeEvent ev, const TelegramView& t)
              {
                switch (ev)
                {
                  case DecodeEvent::kTelegram: c->telegrams.emplace_back(t.bytes(), t.bytes() + t.size()); break;
                  case DecodeEvent::kAck: ++c->acks; break;
                  case DecodeEvent::kNak: ++c->naks; break;
                  case DecodeEvent::kCrcError: ++c->crc_events; break;
                  default: break;
                }
              });
}

TelegramView view(const Bytes& b) { return TelegramView(b.data(), b.size(), true); }

Bytes toBytes(const Frame& f) { return Bytes(f.bytes.begin(), f.bytes.begin() + f.size); }

}  // namespace

// ------------------------------------------------------------------ real device corpus

TEST(Corpus, AllTelegramsDecodeOneByOne)
{
  const auto frames = corpus();
  ASSERT_EQ(frames.size(), 191u);
  TelegramDecoder dec(DecoderRole::kHost);
  for (const auto& f : frames)
  {
    Collected c;
    collect(dec, f.data(), f.size(), &c);
    ASSERT_EQ(c.telegrams.size(), 1u);
    EXPECT_EQ(c.telegrams[0], f);
    EXPECT_TRUE(verifyFrame(f.data(), f.size()));
    EXPECT_EQ(crc16(f.data(), f.size() - 2), f[f.size() - 2] | (f[f.size() - 1] << 8));
  }
  EXPECT_EQ(dec.stats().telegrams, 191u);
  EXPECT_EQ(dec.stats().crc_errors, 0u);
  EXPECT_EQ(dec.stats().bytes_discarded, 0u);
  EXPECT_EQ(dec.buffered(), 0u);
}

TEST(Corpus, EveryReplyTypeDecodes)
{
  const auto frames = corpus();
  int scans = 0, status = 0, types = 0, configs = 0, writes = 0, logs = 0, modes = 0;
  for (const auto& f : frames)
  {
    const TelegramView t = view(f);
    switch (t.command())
    {
      case kReplyValues:
      {
        ScanData s;
        ASSERT_TRUE(decodeScan(t, 0x04, &s));
        EXPECT_EQ(s.size, 361u);
        EXPECT_EQ(s.count_word.raw, 0x4169);
        EXPECT_EQ(s.count_word.units, Units::kMm);
        EXPECT_FALSE(s.count_word.partial);
        EXPECT_FALSE(s.has_indices);
        EXPECT_EQ(s.range_bits, 14);
        EXPECT_EQ(s.status, 0x10);
        AssembledScan a;
        ScanAssembler asmb;
        ASSERT_TRUE(asmb.add(s, &a));
        EXPECT_EQ(a.size, 361u);
        EXPECT_EQ(a.rotations, 2u);
        EXPECT_NEAR(a.angle_min, -M_PI / 2, 1e-9);
        EXPECT_NEAR(a.angle_increment, 0.5 * M_PI / 180, 1e-9);
        for (std::size_t i = 0; i < a.size; ++i)
          EXPECT_TRUE(std::isnan(a.ranges[i]) || std::isinf(a.ranges[i]) ||
                      (a.ranges[i] >= 0.0f && a.ranges[i] <= 16.4f));
        ++scans;
        break;
      }
      case kReplyStatus:
      {
        StatusReply r;
        ASSERT_TRUE(decodeStatus(t, &r));
        EXPECT_EQ(r.software_version, "V02.19 ");
        EXPECT_EQ(r.serial, "05270497");
        EXPECT_EQ(r.scan_angle_deg, 180);
        EXPECT_EQ(r.resolution_centideg, 50);
        EXPECT_EQ(r.baud_code, 0x8019);
        EXPECT_EQ(r.baud, 38400u);
        EXPECT_FALSE(r.permanent_baud);
        EXPECT_EQ(r.units, Units::kMm);
        EXPECT_EQ(r.measuring_mode, 0x04);
        EXPECT_EQ(r.motor_revolutions, 148);
        EXPECT_EQ(r.lms_address, 0);
        EXPECT_TRUE(r.laser_on);
        EXPECT_EQ(r.boot_prom_version, "V02.02 ");
        EXPECT_EQ(r.variant_type, 0);
        EXPECT_TRUE(r.operating_mode == 0x25 || r.operating_mode == 0x24 || r.operating_mode == 0x00);
        EXPECT_TRUE(r.status == 0x10 || r.status == 0x11);
        ++status;
        break;
      }
      case kReplyType:
      {
        std::string s;
        ASSERT_TRUE(decodeTypeString(t, &s));
        EXPECT_EQ(s, "LMS200;S18063;V02.19 ");
        ++types;
        break;
      }
      case kReplyConfig:
      {
        ConfigBlock c;
        uint8_t st = 0;
        ASSERT_TRUE(decodeConfig(t, &c, &st));
        EXPECT_EQ(c.blanking(), 0);
        EXPECT_EQ(c.stopThreshold(), 0x70);
        EXPECT_EQ(c.sensitivity(), 0);
        EXPECT_EQ(c.availability(), 0);
        EXPECT_FALSE(c.realTimeIndices());
        EXPECT_EQ(c.measuringMode(), 0x04);
        EXPECT_EQ(c.units(), Units::kMm);
        EXPECT_EQ(c.dazzleEvaluation(), 2);
        ++configs;
        break;
      }
      case kReplyWriteConfig:
      {
        ConfigWriteReply w;
        ASSERT_TRUE(decodeConfigWrite(t, &w));
        EXPECT_TRUE(w.accepted);
        EXPECT_EQ(w.config.measuringMode(), 0x04);
        EXPECT_EQ(w.config.units(), Units::kMm);
        ++writes;
        break;
      }
      case kReplyErrorLog:
      {
        std::vector<ErrorEntry> e;
        uint8_t st = 0;
        ASSERT_TRUE(decodeErrorLog(t, &e, &st));
        EXPECT_EQ(e.size(), 11u);
        EXPECT_EQ(st, 0x11);
        ++logs;
        break;
      }
      case kReplySwitchMode:
      {
        ModeSwitchReply m;
        ASSERT_TRUE(decodeModeSwitch(t, &m));
        EXPECT_TRUE(m.ok());
        ++modes;
        break;
      }
      default: ADD_FAILURE() << "unexpected reply code " << int(t.command());
    }
  }
  EXPECT_EQ(scans, 60);
  EXPECT_EQ(status, 24);
  EXPECT_EQ(types, 12);
  EXPECT_EQ(configs, 12);
  EXPECT_EQ(writes, 12);
  EXPECT_EQ(logs, 5);
  EXPECT_EQ(modes, 66);
}

TEST(Corpus, RealScanValues)
{
  const auto v = loadHexLines(std::string(SICK_LMS_TEST_DATA) + "/realdevice-vectors.txt");
  ASSERT_EQ(v.size(), 7u);
  const Bytes& b0 = v[5];
  ScanData s;
  ASSERT_TRUE(decodeScan(view(b0), 0x04, &s));
  ASSERT_EQ(s.size, 361u);
  EXPECT_EQ(s.counts[0], 0x00D3);  // 211 mm
  EXPECT_FLOAT_EQ(rangeToMetres(s.counts[0], s.range_bits, s.count_word.units), 0.211f);
  // Value 0x3FFB: "SNR too small" in the 16 m mode -> NaN.
  std::size_t snr = 0;
  for (std::size_t i = 0; i < s.size; ++i)
    if (s.raw[i] == 0x3FFB)
      snr = i;
  ASSERT_GT(snr, 0u);
  EXPECT_EQ(classifyRange(s.counts[snr], 14), RangeCode::kSnrTooSmall);
  float m[kMaxValuesPerTelegram];
  scanToMetres(s, m);
  EXPECT_TRUE(std::isnan(m[snr]));
  // The same words read as 13-bit (mode 00h) put bit 13 in the flags.
  ScanData s13;
  ASSERT_TRUE(decodeScan(view(b0), 0x00, &s13));
  EXPECT_EQ(s13.flags[snr], 1);
}

TEST(Corpus, ConcatenatedStreamAnyChunking)
{
  const auto frames = corpus();
  Bytes stream;
  for (const auto& f : frames)
    stream.insert(stream.end(), f.begin(), f.end());
  std::mt19937 rng(7);
  for (int chunking = 0; chunking < 3; ++chunking)
  {
    TelegramDecoder dec(DecoderRole::kHost);
    Collected c;
    std::size_t i = 0;
    while (i < stream.size())
    {
      std::size_t n = chunking == 0 ? 1 : (chunking == 1 ? stream.size() : 1 + rng() % 700);
      n = std::min(n, stream.size() - i);
      collect(dec, stream.data() + i, n, &c);
      EXPECT_LE(dec.buffered(), kMaxFrameBytes);
      i += n;
    }
    ASSERT_EQ(c.telegrams.size(), frames.size()) << "chunking " << chunking;
    for (std::size_t k = 0; k < frames.size(); ++k)
      EXPECT_EQ(c.telegrams[k], frames[k]);
    EXPECT_EQ(dec.stats().bytes_discarded, 0u);
  }
}

// ------------------------------------------------------------------ corrupt input

TEST(Decoder, HugeLenNeverOverruns)
{
  const auto frames = corpus();
  for (uint16_t len : { 0xFFFF, 0x0327, 0x8000, 0x0000, 0x0001 })
  {
    TelegramDecoder dec(DecoderRole::kHost);
    Bytes s = { 0x02, 0x80, static_cast<uint8_t>(len & 0xFF), static_cast<uint8_t>(len >> 8), 0xB0, 0x69 };
    s.insert(s.end(), frames[0].begin(), frames[0].end());
    Collected c;
    for (uint8_t b : s)
    {
      collect(dec, &b, 1, &c);
      ASSERT_LE(dec.buffered(), kMaxFrameBytes);
    }
    ASSERT_EQ(c.telegrams.size(), 1u) << len;
    EXPECT_EQ(c.telegrams[0], frames[0]);
    EXPECT_GE(dec.stats().bad_lengths, 1u);
  }
}

TEST(Decoder, MaximalLegalLenWithBadCrcRecoversFramesInside)
{
  // A corrupt header claiming LEN 806 swallows the next frames; after the CRC
  // fails the decoder must find them again in what it buffered.
  const auto frames = corpus();
  Bytes s = { 0x02, 0x80, 0x26, 0x03 };
  std::vector<Bytes> expect;
  std::size_t total = 0;
  for (std::size_t k = 0; total < 2 * kMaxFrameBytes; ++k)
  {
    s.insert(s.end(), frames[k].begin(), frames[k].end());
    expect.push_back(frames[k]);
    total += frames[k].size();
  }
  TelegramDecoder dec(DecoderRole::kHost);
  Collected c;
  collect(dec, s.data(), s.size(), &c);
  EXPECT_EQ(c.telegrams, expect);
  EXPECT_EQ(dec.stats().crc_errors, 1u);
  EXPECT_EQ(c.crc_events, 1);
}

TEST(Decoder, GarbageAndStrayAckNakResync)
{
  const auto frames = corpus();
  std::mt19937 rng(12345);
  Bytes stream;
  std::vector<Bytes> expect;
  for (int round = 0; round < 3; ++round)
    for (const auto& f : frames)
    {
      const int g = static_cast<int>(rng() % 40);
      for (int i = 0; i < g; ++i)
      {
        const uint32_t r = rng() % 10;
        // Garbage biased towards the bytes that look like framing.
        const uint8_t b = r == 0 ? kStx : r == 1 ? 0x80 : r == 2 ? kAck : r == 3 ? kNak : static_cast<uint8_t>(rng());
        stream.push_back(b);
      }
      // Sometimes a truncated copy of a frame: header ok, body cut.
      if (rng() % 5 == 0)
        stream.insert(stream.end(), f.begin(), f.begin() + static_cast<long>(1 + rng() % (f.size() - 1)));
      stream.insert(stream.end(), f.begin(), f.end());
      expect.push_back(f);
    }
  for (int feeding = 0; feeding < 2; ++feeding)
  {
    TelegramDecoder dec(DecoderRole::kHost);
    Collected c;
    if (feeding == 0)
      collect(dec, stream.data(), stream.size(), &c);
    else
      for (uint8_t b : stream)
      {
        collect(dec, &b, 1, &c);
        ASSERT_LE(dec.buffered(), kMaxFrameBytes);
      }
    ASSERT_EQ(c.telegrams.size(), expect.size());
    EXPECT_EQ(c.telegrams, expect);
    EXPECT_EQ(c.acks + c.naks, 0);  // no request pending: 06/15 are garbage
    EXPECT_GT(dec.stats().bytes_discarded, 0u);
    EXPECT_GT(dec.stats().resyncs, 0u);
  }
}

TEST(Decoder, AckNakOnlyWhenRequestPending)
{
  const Bytes a0 = { 0x02, 0x80, 0x03, 0x00, 0xA0, 0x00, 0x10, 0x16, 0x0A };
  TelegramDecoder dec(DecoderRole::kHost);
  Collected c;
  Bytes s = { kAck };
  s.insert(s.end(), a0.begin(), a0.end());
  collect(dec, s.data(), s.size(), &c);
  EXPECT_EQ(c.acks, 0);
  EXPECT_EQ(c.telegrams.size(), 1u);
  EXPECT_EQ(dec.stats().bytes_discarded, 1u);

  dec.setRequestPending(true);
  collect(dec, s.data(), s.size(), &c);
  EXPECT_EQ(c.acks, 1);
  EXPECT_EQ(c.telegrams.size(), 2u);
  EXPECT_FALSE(dec.requestPending());

  dec.setRequestPending(true);
  const uint8_t nak[] = { kNak, kNak };
  collect(dec, nak, 2, &c);
  EXPECT_EQ(c.naks, 1);  // the second one arrives with nothing pending
  EXPECT_EQ(dec.stats().naks, 1u);

  // A 06 inside a frame is data, even with a request pending.
  const uint8_t r06[] = { 0x3A };
  Frame f = encodeReply(0, r06, 1, kAck);
  dec.setRequestPending(true);
  Collected c2;
  collect(dec, f.data(), f.size, &c2);
  EXPECT_EQ(c2.acks, 0);
  EXPECT_EQ(c2.telegrams.size(), 1u);
}

TEST(Decoder, AddressFiltering)
{
  const uint8_t p[] = { 0xA0, 0x00 };
  const Frame own = encodeReply(5, p, 2, 0x10);
  const Frame other = encodeReply(0, p, 2, 0x10);
  TelegramDecoder dec(DecoderRole::kHost, 5);
  Collected c;
  collect(dec, other.data(), other.size, &c);
  collect(dec, own.data(), own.size, &c);
  ASSERT_EQ(c.telegrams.size(), 1u);
  EXPECT_EQ(c.telegrams[0][1], 0x85);

  // Device side: own address and broadcast accepted, replies and others ignored.
  TelegramDecoder devdec(DecoderRole::kDevice, 5);
  Collected d;
  const uint8_t cmd[] = { 0x31 };
  for (uint8_t a : { 0, 5, 6 })
  {
    Frame f = encodeRequest(a, cmd, 1);
    collect(devdec, f.data(), f.size, &d);
  }
  collect(devdec, own.data(), own.size, &d);
  EXPECT_EQ(d.telegrams.size(), 2u);
}

TEST(Decoder, ViewStaysValidUntilNextFeed)
{
  const auto frames = corpus();
  Bytes s = frames[0];
  s.insert(s.end(), frames[1].begin(), frames[1].end());
  TelegramDecoder dec(DecoderRole::kHost);
  std::size_t used = 0;
  ASSERT_EQ(dec.feed(s.data(), s.size(), &used), DecodeEvent::kTelegram);
  EXPECT_EQ(Bytes(dec.telegram().bytes(), dec.telegram().bytes() + dec.telegram().size()), frames[0]);
  std::size_t used2 = 0;
  ASSERT_EQ(dec.feed(s.data() + used, s.size() - used, &used2), DecodeEvent::kTelegram);
  EXPECT_EQ(Bytes(dec.telegram().bytes(), dec.telegram().bytes() + dec.telegram().size()), frames[1]);
  EXPECT_EQ(used + used2, s.size());
  EXPECT_EQ(dec.feed(nullptr, 0, &used2), DecodeEvent::kNone);
}

TEST(Decoder, ScanDecoderRejectsInconsistentLengths)
{
  uint16_t w[181] = {};
  Frame f = encodeScan(0, w, 181, Units::kCm, false, 0, nullptr, 0x10);
  ASSERT_TRUE(verifyFrame(f.data(), f.size));
  ScanData s;
  EXPECT_TRUE(decodeScan(TelegramView(f.data(), f.size, true), 0, &s));
  // Claim 200 values in a 181-value telegram.
  Bytes b(f.bytes.begin(), f.bytes.begin() + f.size);
  b[5] = 200;
  const uint16_t crc = crc16(b.data(), b.size() - 2);
  b[b.size() - 2] = crc & 0xFF;
  b[b.size() - 1] = crc >> 8;
  EXPECT_FALSE(decodeScan(view(b), 0, &s));
  // Reserved unit bits.
  b[5] = 181;
  b[6] = 0x80;
  EXPECT_FALSE(decodeScan(view(b), 0, &s));
}

TEST(Decoder, RealTimeIndicesDetectedFromLength)
{
  uint16_t w[181];
  for (int i = 0; i < 181; ++i)
    w[i] = static_cast<uint16_t>(100 + i);
  const uint8_t idx[2] = { 42, 7 };
  Frame f = encodeScan(0, w, 181, Units::kCm, false, 0, idx, 0x10);
  ScanData s;
  ASSERT_TRUE(decodeScan(TelegramView(f.data(), f.size, true), 0, &s));
  EXPECT_TRUE(s.has_indices);
  EXPECT_EQ(s.scan_index, 42);
  EXPECT_EQ(s.telegram_index, 7);
  EXPECT_EQ(s.counts[180], 280);
  EXPECT_EQ(f.size, 374u);
}

// ------------------------------------------------------------------ special codes

TEST(Ranges, SpecialCodesRep117)
{
  for (int bits : { 13, 14, 15 })
  {
    const uint16_t m = static_cast<uint16_t>((1u << bits) - 1u);
    EXPECT_TRUE(std::isinf(rangeToMetres(m - 8, bits, Units::kCm)));
    EXPECT_GT(rangeToMetres(m - 8, bits, Units::kCm), 0.0f);
    for (int d : { 0, 1, 2, 4, 5 })
      EXPECT_TRUE(std::isnan(rangeToMetres(m - d, bits, Units::kMm))) << bits << " " << d;
    EXPECT_FLOAT_EQ(rangeToMetres(m - 9, bits, Units::kMm), (m - 9) * 0.001f);
  }
  EXPECT_EQ(classifyRange(8183, 13), RangeCode::kBeyondMax);
  EXPECT_EQ(classifyRange(8191, 13), RangeCode::kNoStopSignal);
  EXPECT_EQ(classifyRange(8190, 13), RangeCode::kDazzling);
  EXPECT_EQ(classifyRange(8189, 13), RangeCode::kOverflow);
  EXPECT_EQ(classifyRange(8187, 13), RangeCode::kSnrTooSmall);
  EXPECT_EQ(classifyRange(8186, 13), RangeCode::kChannelError);
  EXPECT_EQ(classifyRange(0x3FF7, 14), RangeCode::kBeyondMax);
  EXPECT_EQ(classifyRange(32759, 15), RangeCode::kBeyondMax);
  EXPECT_EQ(classifyRange(8182, 13), RangeCode::kValid);
  EXPECT_FLOAT_EQ(rangeToMetres(8182, 13, Units::kCm), 81.82f);
  EXPECT_FLOAT_EQ(rangeToMetres(250, 13, Units::kCm), 2.5f);
  EXPECT_FLOAT_EQ(rangeToMetres(250, 13, Units::kMm), 0.25f);
}

TEST(Ranges, EncodeRoundTrip)
{
  EXPECT_EQ(metresToRange(2.5f, 13, Units::kCm), 250);
  EXPECT_EQ(metresToRange(std::numeric_limits<float>::infinity(), 13, Units::kCm), 8183);
  EXPECT_EQ(metresToRange(200.0f, 13, Units::kCm), 8183);
  EXPECT_EQ(metresToRange(std::nanf(""), 13, Units::kCm), 8191);
  EXPECT_EQ(metresToRange(9.0f, 13, Units::kMm), 8183);
  EXPECT_EQ(metresToRange(-1.0f, 13, Units::kMm), 0);
}

// ------------------------------------------------------------------ assembly

namespace
{

/// Partial scan of raster r whose value k encodes its own angle slot (4k + r) in cm.
ScanData partial(int raster, const uint8_t* idx = nullptr)
{
  const std::size_t n = raster == 0 ? 181 : 180;
  uint16_t w[181];
  for (std::size_t k = 0; k < n; ++k)
    w[k] = static_cast<uint16_t>(100 + 4 * k + raster);
  Frame f = encodeScan(0, w, n, Units::kCm, true, static_cast<uint8_t>(raster), idx, 0x10);
  ScanData s;
  EXPECT_TRUE(decodeScan(TelegramView(f.data(), f.size, true), 0, &s));
  return s;
}

}  // namespace

TEST(Assembler, QuarterDegreeFromFourRotations)
{
  ScanAssembler a(0.25);
  AssembledScan out;
  EXPECT_FALSE(a.add(partial(0), &out));
  EXPECT_FALSE(a.add(partial(1), &out));
  EXPECT_FALSE(a.add(partial(2), &out));
  ASSERT_TRUE(a.add(partial(3), &out));
  EXPECT_EQ(out.size, 721u);
  EXPECT_EQ(out.rotations, 4u);
  EXPECT_TRUE(out.interlaced);
  EXPECT_NEAR(out.angle_min, -M_PI / 2, 1e-12);
  EXPECT_NEAR(out.angle_increment, 0.25 * M_PI / 180, 1e-12);
  for (std::size_t i = 0; i < 721; ++i)
    ASSERT_FLOAT_EQ(out.ranges[i], (100 + i) * 0.01f) << i;
  // A second scan needs four more rotations.
  EXPECT_FALSE(a.add(partial(0), &out));
}

TEST(Assembler, HalfDegreeUsesRasters0And2)
{
  ScanAssembler a(0.5);
  AssembledScan out;
  EXPECT_FALSE(a.add(partial(0), &out));
  EXPECT_FALSE(a.add(partial(1), &out));
  ASSERT_TRUE(a.add(partial(2), &out));
  EXPECT_FALSE(a.add(partial(3), &out));
  EXPECT_EQ(out.size, 361u);
  EXPECT_EQ(out.rotations, 3u);
  for (std::size_t i = 0; i < 361; ++i)
    ASSERT_FLOAT_EQ(out.ranges[i], (100 + 2 * i) * 0.01f) << i;
}

TEST(Assembler, OneDegreeFromRaster0)
{
  ScanAssembler a(1.0);
  AssembledScan out;
  ASSERT_TRUE(a.add(partial(0), &out));
  EXPECT_EQ(out.size, 181u);
  EXPECT_EQ(out.rotations, 1u);
  EXPECT_FALSE(a.add(partial(1), &out));
  EXPECT_FLOAT_EQ(out.ranges[180], (100 + 720) * 0.01f);
}

TEST(Assembler, OutOfOrderAndDroppedRotationsRestart)
{
  ScanAssembler a(0.25);
  AssembledScan out;
  EXPECT_FALSE(a.add(partial(0), &out));
  EXPECT_FALSE(a.add(partial(2), &out));  // raster 1 missing
  EXPECT_FALSE(a.add(partial(3), &out));
  EXPECT_EQ(a.restarts(), 1u);
  // With indices a gap in the rotation counter aborts the merge.
  const uint8_t i0[2] = { 10, 0 }, i1[2] = { 11, 1 }, i2[2] = { 13, 2 }, i3[2] = { 14, 3 };
  EXPECT_FALSE(a.add(partial(0, i0), &out));
  EXPECT_FALSE(a.add(partial(1, i1), &out));
  EXPECT_FALSE(a.add(partial(2, i2), &out));
  EXPECT_FALSE(a.add(partial(3, i3), &out));
  EXPECT_EQ(a.restarts(), 2u);
  const uint8_t j0[2] = { 15, 4 }, j1[2] = { 16, 5 }, j2[2] = { 17, 6 }, j3[2] = { 18, 7 };
  EXPECT_FALSE(a.add(partial(0, j0), &out));
  EXPECT_FALSE(a.add(partial(1, j1), &out));
  EXPECT_FALSE(a.add(partial(2, j2), &out));
  EXPECT_TRUE(a.add(partial(3, j3), &out));
}

TEST(Assembler, CompleteScansAndRejects)
{
  ScanAssembler a;
  AssembledScan out;
  for (const auto& c :
       { std::make_tuple(181, 180.0, 1u), std::make_tuple(361, 180.0, 2u), std::make_tuple(101, 100.0, 1u),
         std::make_tuple(201, 100.0, 2u), std::make_tuple(401, 100.0, 4u) })
  {
    const std::size_t n = std::get<0>(c);
    std::vector<uint16_t> w(n, 8183);
    w[0] = 8191;
    w[1] = 123;
    Frame f = encodeScan(0, w.data(), n, Units::kMm, false, 0, nullptr, 0x10);
    ScanData s;
    ASSERT_TRUE(decodeScan(TelegramView(f.data(), f.size, true), 0, &s));
    ASSERT_TRUE(a.add(s, &out)) << n;
    EXPECT_EQ(out.size, n);
    EXPECT_EQ(out.rotations, std::get<2>(c));
    EXPECT_NEAR(out.angle_min, -std::get<1>(c) / 2 * M_PI / 180, 1e-12);
    EXPECT_NEAR(out.angle_increment * (n - 1), std::get<1>(c) * M_PI / 180, 1e-9);
    EXPECT_TRUE(std::isnan(out.ranges[0]));
    EXPECT_FLOAT_EQ(out.ranges[1], 0.123f);
    EXPECT_TRUE(std::isinf(out.ranges[2]));
  }
  std::vector<uint16_t> w(150, 0);
  Frame f = encodeScan(0, w.data(), w.size(), Units::kMm, false, 0, nullptr, 0x10);
  ScanData s;
  ASSERT_TRUE(decodeScan(TelegramView(f.data(), f.size, true), 0, &s));
  EXPECT_FALSE(a.add(s, &out));
  EXPECT_EQ(a.rejected(), 1u);
  EXPECT_FALSE(a.setResolution(0.3));
}
