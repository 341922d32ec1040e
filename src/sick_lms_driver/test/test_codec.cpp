/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Codec tests: CRC, framing, builders and reply decoders against the
// verified vectors of the LMS 2xx telegram listing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/crc.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/telegram.h"
#include "test_util.h"

using namespace sick_lms_driver;

namespace
{

std::vector<uint8_t> hex(const std::string& s)
{
  std::vector<uint8_t> out;
  std::size_t i = 0;
  while (i < s.size())
  {
    if (s[i] == '"')
    {
      const std::size_t e = s.find('"', i + 1);
      for (std::size_t k = i + 1; k < e; ++k)
        out.push_back(static_cast<uint8_t>(s[k]));
      i = e + 1;
      continue;
    }
    if (std::isxdigit(static_cast<unsigned char>(s[i])) && i + 1 < s.size() &&
        std::isxdigit(static_cast<unsigned char>(s[i + 1])))
    {
      out.push_back(static_cast<uint8_t>(std::strtoul(s.substr(i, 2).c_str(), nullptr, 16)));
      i += 2;
      continue;
    }
    ++i;
  }
  return out;
}

std::vector<uint8_t> bytes(const Frame& f) { return std::vector<uint8_t>(f.bytes.begin(), f.bytes.begin() + f.size); }

/// Decodes a whole buffer and returns the telegrams (copied) in order.
std::vector<std::vector<uint8_t>> decodeAll(TelegramDecoder& dec, const std::vector<uint8_t>& in)
{
  std::vector<std::vector<uint8_t>> out;
  dec.feedAll(in.data(), in.size(),
              [&](DecodeEvent ev, const TelegramView& t)
              {
                if (ev == DecodeEvent::kTelegram)
                  out.emplace_back(t.bytes(), t.bytes() + t.size());
              });
  return out;
}

}  // namespace

// ------------------------------------------------------------------ CRC

TEST(Crc, WorkedExamples)
{
  const auto a = hex("02 00 01 00 31");
  EXPECT_EQ(crc16(a.data(), a.size()), 0x1215);
  const auto b = hex("02 00 0A 00 20 00 \"SICK_LMS\"");
  EXPECT_EQ(crc16(b.data(), b.size()), 0xC5BE);
}

TEST(Crc, LastByteChangesOnlyLowByte)
{
  const uint8_t statuses[] = { 0x10, 0x11, 0x18, 0x30 };
  const uint16_t crcs[] = { 0x0A16, 0x0A17, 0x0A1E, 0x0A36 };
  for (int i = 0; i < 4; ++i)
  {
    const uint8_t t[] = { 0x02, 0x80, 0x03, 0x00, 0xA0, 0x00, statuses[i] };
    EXPECT_EQ(crc16(t, sizeof(t)), crcs[i]);
  }
}

// ------------------------------------------------------------------ host -> sensor vectors (section 1.5)

TEST(Commands, Section15Vectors)
{
  const std::vector<std::pair<std::string, Frame>> cases = {
    { "02 00 01 00 10 34 12", makeReset() },
    { "02 00 0A 00 20 00 53 49 43 4B 5F 4C 4D 53 BE C5", makeInstallationMode() },
    { "02 00 02 00 20 24 34 08", makeStartContinuous() },
    { "02 00 02 00 20 25 35 08", makeStopContinuous() },
    { "02 00 02 00 20 2A 3A 08", makeStartPartialScans() },
    { "02 00 02 00 20 42 52 08", makeBaudSwitch(9600) },
    { "02 00 02 00 20 41 51 08", makeBaudSwitch(19200) },
    { "02 00 02 00 20 40 50 08", makeBaudSwitch(38400) },
    { "02 00 02 00 20 48 58 08", makeBaudSwitch(500000) },
    { "02 00 02 00 30 01 31 18", makeRequestValues(kValuesFullScan) },
    { "02 00 01 00 31 15 12", makeStatusRequest() },
    { "02 00 01 00 32 16 12", makeErrorLogRequest() },
    { "02 00 01 00 3A 1E 12", makeTypeRequest() },
    { "02 00 05 00 3B B4 00 32 00 3B 1F", makeVariant(180, 50) },
    { "02 00 05 00 3B B4 00 64 00 97 49", makeVariant(180, 100) },
    { "02 00 05 00 3B 64 00 64 00 1D 0F", makeVariant(100, 100) },
    { "02 00 05 00 3B 64 00 32 00 B1 59", makeVariant(100, 50) },
    { "02 00 05 00 3B 64 00 19 00 E7 72", makeVariant(100, 25) },
    { "02 00 01 00 74 50 12", makeConfigRequest() },
  };
  for (const auto& c : cases)
    EXPECT_EQ(bytes(c.second), hex(c.first)) << c.first;
}

TEST(Commands, VectorsWithoutBuilderFrameAndVerify)
{
  // Telegrams a driver never builds (test password, subrange, 66h) still frame identically.
  const char* wires[] = { "02 00 0A 00 20 30 53 49 43 4B 5F 4C 4D 53 EE F5", "02 00 06 00 20 27 1B 00 2B 01 FF FE",
                          "02 00 02 00 66 00 9C 4E", "02 00 02 00 66 01 9D 4E" };
  for (const char* w : wires)
  {
    const auto v = hex(w);
    EXPECT_TRUE(verifyFrame(v.data(), v.size())) << w;
    const Frame f = encodeRequest(0, v.data() + 4, v.size() - 6);
    EXPECT_EQ(bytes(f), v) << w;
  }
}

TEST(Commands, InvalidArgumentsGiveEmptyFrames)
{
  EXPECT_EQ(makeBaudSwitch(57600).size, 0u);
  EXPECT_EQ(makeVariant(180, 25).size, 0u);
  EXPECT_EQ(makeVariant(90, 50).size, 0u);
  EXPECT_EQ(makeInstallationMode("short").size, 0u);
  EXPECT_EQ(makeSwitchMode(kModeInstallation).size, 0u);
  EXPECT_EQ(makeRequestValues(0x05).size, 0u);
  uint8_t big[kMaxLen + 1] = {};
  EXPECT_EQ(encodeRequest(0, big, sizeof(big)).size, 0u);
  EXPECT_EQ(encodeRequest(0, big, kMaxLen).size, kMaxFrameBytes);
}

TEST(Commands, BaudModeRoundTrip)
{
  for (uint32_t b : { 9600u, 19200u, 38400u, 500000u })
  {
    uint8_t m = 0;
    ASSERT_TRUE(baudToMode(b, &m));
    EXPECT_EQ(modeToBaud(m), b);
    EXPECT_EQ(baudCodeToBaud(baudToBaudCode(b)), b);
  }
  EXPECT_EQ(modeToBaud(0x43), 0u);
}

TEST(Commands, ConfigWriteCarriesBlock)
{
  ConfigBlock c;
  c.setUnits(Units::kMm);
  c.setMeasuringMode(0x04);
  c.setRealTimeIndices(true);
  const Frame f = makeConfigWrite(c);
  ASSERT_EQ(f.size, kFrameOverhead + 1 + kConfigSize);
  EXPECT_EQ(f.bytes[4], 0x77);
  EXPECT_EQ(f.bytes[5 + 4], 0x02);
  EXPECT_EQ(f.bytes[5 + 5], 0x04);
  EXPECT_EQ(f.bytes[5 + 6], 0x01);
  EXPECT_TRUE(verifyFrame(f.data(), f.size));
}

// ------------------------------------------------------------------ sensor -> host vectors (section 1.5)

TEST(Replies, Section15Vectors)
{
  TelegramDecoder dec(DecoderRole::kHost);
  {
    for (const char* w : { "02 80 03 00 A0 00 10 16 0A", "02 80 03 00 A0 00 18 1E 0A", "02 80 03 00 A0 00 30 36 0A" })
    {
      auto t = decodeAll(dec, hex(w));
      ASSERT_EQ(t.size(), 1u) << w;
      ModeSwitchReply r;
      ASSERT_TRUE(decodeModeSwitch(TelegramView(t[0].data(), t[0].size(), true), &r));
      EXPECT_TRUE(r.ok());
      EXPECT_EQ(r.status, hex(w)[6]);
    }
  }
  {
    auto t = decodeAll(dec, hex("02 80 02 00 91 10 79 30"));
    ASSERT_EQ(t.size(), 1u);
    EXPECT_TRUE(isResetAck(TelegramView(t[0].data(), t[0].size(), true)));
  }
  {
    auto t = decodeAll(dec, hex("02 80 02 00 92 10 7F 33"));
    ASSERT_EQ(t.size(), 1u);
    TelegramView v(t[0].data(), t[0].size(), true);
    EXPECT_TRUE(isIncorrectCommand(v));
    EXPECT_EQ(v.status(), 0x10);
  }
  {
    auto t = decodeAll(dec, hex("02 80 07 00 BB 01 B4 00 32 00 10 03 9D"));
    ASSERT_EQ(t.size(), 1u);
    VariantReply r;
    ASSERT_TRUE(decodeVariant(TelegramView(t[0].data(), t[0].size(), true), &r));
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.angle_deg, 180);
    EXPECT_EQ(r.resolution_centideg, 50);
    EXPECT_EQ(r.status, 0x10);
  }
  for (const auto& p : { std::make_pair("02 80 17 00 BA \"LMS200;301063;V02.10 \" 10 22 61", "LMS200;301063;V02.10 "),
                         std::make_pair("02 80 17 00 BA \"LMS200;S18063;V02.19 \" 10 85 6A", "LMS200;S18063;V02.19 ") })
  {
    auto t = decodeAll(dec, hex(p.first));
    ASSERT_EQ(t.size(), 1u) << p.first;
    std::string type;
    ASSERT_TRUE(decodeTypeString(TelegramView(t[0].data(), t[0].size(), true), &type));
    EXPECT_EQ(type, p.second);
  }
  // 90h power-on: the listing prints CRC 63 56, the correct value is 63 5E.
  {
    auto t = decodeAll(dec, hex("02 80 17 00 90 \"LMS200;301063;V02.10 \" 10 63 5E"));
    ASSERT_EQ(t.size(), 1u);
    std::string type;
    ASSERT_TRUE(decodeTypeString(TelegramView(t[0].data(), t[0].size(), true), &type));
    EXPECT_EQ(type, "LMS200;301063;V02.10 ");
    EXPECT_TRUE(decodeAll(dec, hex("02 80 17 00 90 \"LMS200;301063;V02.10 \" 10 63 56")).empty());
  }
  EXPECT_EQ(dec.stats().crc_errors, 1u);
}

TEST(Replies, ViewsWithInconsistentLengthAreInvalid)
{
  // LEN 1 in a reply leaves no room for the status byte.
  const uint8_t short_reply[] = { 0x02, 0x80, 0x01, 0x00, 0xB0, 0x00, 0x00 };
  EXPECT_FALSE(TelegramView(short_reply, sizeof(short_reply), true).valid());
  EXPECT_TRUE(TelegramView(short_reply, sizeof(short_reply), false).valid());
  ScanData s;
  EXPECT_FALSE(decodeScan(TelegramView(short_reply, sizeof(short_reply), true), 0, &s));
  // LEN larger than the bytes the view holds.
  const uint8_t a0[] = { 0x02, 0x80, 0x09, 0x00, 0xA0, 0x00, 0x10, 0x16, 0x0A };
  EXPECT_FALSE(TelegramView(a0, sizeof(a0), true).valid());
  ModeSwitchReply m;
  EXPECT_FALSE(decodeModeSwitch(TelegramView(a0, sizeof(a0), true), &m));
}

TEST(Replies, EncodeReplyMatchesVectors)
{
  const uint8_t a0[] = { 0xA0, 0x00 };
  EXPECT_EQ(bytes(encodeReply(0, a0, 2, 0x10)), hex("02 80 03 00 A0 00 10 16 0A"));
  const uint8_t r91[] = { 0x91 };
  EXPECT_EQ(bytes(encodeReply(0, r91, 1, 0x10)), hex("02 80 02 00 91 10 79 30"));
  const uint8_t r92[] = { 0x92 };
  EXPECT_EQ(bytes(encodeReply(0, r92, 1, 0x10)), hex("02 80 02 00 92 10 7F 33"));
  const uint8_t bb[] = { 0xBB, 0x01, 0xB4, 0x00, 0x32, 0x00 };
  EXPECT_EQ(bytes(encodeReply(0, bb, sizeof(bb), 0x10)), hex("02 80 07 00 BB 01 B4 00 32 00 10 03 9D"));
  std::vector<uint8_t> ba = hex("BA \"LMS200;301063;V02.10 \"");
  EXPECT_EQ(bytes(encodeReply(0, ba.data(), ba.size(), 0x10)),
            hex("02 80 17 00 BA \"LMS200;301063;V02.10 \" 10 22 61"));
}

TEST(HotPath, StreamDecodeAllocatesNothing)
{
  // 180 deg / 0.5 deg and interlaced telegrams, fed in odd chunks with garbage between.
  std::vector<uint8_t> stream;
  std::vector<uint16_t> w(361);
  for (int k = 0; k < 40; ++k)
  {
    for (std::size_t i = 0; i < w.size(); ++i)
      w[i] = static_cast<uint16_t>((i * 37 + k) % 8200);
    const bool partial = k % 2 == 1;
    const uint8_t raster = static_cast<uint8_t>((k / 2) % 4);
    const Frame f = partial ? encodeScan(0, w.data(), raster == 0 ? 181 : 180, Units::kCm, true, raster, nullptr, 0x10)
                            : encodeScan(0, w.data(), 361, Units::kMm, false, 0, nullptr, 0x10);
    stream.insert(stream.end(), f.bytes.begin(), f.bytes.begin() + f.size);
    stream.insert(stream.end(), { 0x02, 0x80, 0x15, 0x06, 0x33 });
  }
  TelegramDecoder dec(DecoderRole::kHost);
  ScanAssembler assembler(0.25);
  ScanData scan;
  AssembledScan out;
  std::size_t scans = 0, decoded = 0;
  const uint64_t before = test::allocationCount();
  for (std::size_t off = 0; off < stream.size(); off += 97)
  {
    dec.feedAll(stream.data() + off, std::min<std::size_t>(97, stream.size() - off),
                [&](DecodeEvent ev, const TelegramView& t)
                {
                  if (ev != DecodeEvent::kTelegram || !decodeScan(t, 0x00, &scan))
                    return;
                  ++decoded;
                  scans += assembler.add(scan, &out) ? 1 : 0;
                });
  }
  const uint64_t allocations = test::allocationCount() - before;
  EXPECT_EQ(allocations, 0u);
  // The counter does see allocations.
  static std::vector<int>* volatile sink = nullptr;
  sink = new std::vector<int>(10);
  EXPECT_GE(test::allocationCount() - before, 2u);
  delete sink;
  EXPECT_EQ(decoded, 40u);
  EXPECT_GE(scans, 20u);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
