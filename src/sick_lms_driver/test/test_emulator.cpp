/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Lms2xxEmulator over a real pseudo-terminal, with the shared host client
 * (test_util.h) built on the protocol core.
 */
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/emulator.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/scan_timing.h"
#include "sick_lms_driver/telegram.h"
#include "test_util.h"

using namespace sick_lms_driver;

namespace
{

using test::Event;
using test::findTelegram;
using Client = test::HostClient;

double now() { return test::steadySeconds(); }

std::string linkPath(const char* name) { return test::uniquePath(std::string("emu_") + name); }

/// Switch emulator and client to \p baud.
void switchBaud(Client& c, uint32_t baud)
{
  auto ev = c.transact(makeBaudSwitch(baud), kReplySwitchMode);
  const Event* a0 = findTelegram(ev, kReplySwitchMode);
  ASSERT_NE(a0, nullptr);
  ModeSwitchReply r;
  ASSERT_TRUE(decodeModeSwitch(a0->view(), &r));
  ASSERT_TRUE(r.ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(c.setBaud(baud));
}

/// Counts B0h telegrams over \p seconds after the first one; returns the rate [Hz].
double measureRate(Client& c, double seconds, std::vector<ScanData>* scans = nullptr, uint8_t mode = 0)
{
  double first = -1, last = -1;
  int n = 0;
  c.readFor(seconds + 1.0,
            [&](const Event& e)
            {
              if (e.type != DecodeEvent::kTelegram || e.code() != kReplyValues)
                return false;
              if (scans)
              {
                ScanData s;
                EXPECT_TRUE(decodeScan(e.view(), mode, &s));
                scans->push_back(s);
              }
              if (first < 0)
                first = e.t;
              else
                ++n;
              last = e.t;
              return last - first >= seconds;
            });
  return (n > 0 && last > first) ? n / (last - first) : 0.0;
}

class EmulatorTest : public ::testing::Test
{
protected:
  void startEmulator(const char* name, EmulatorOptions o = EmulatorOptions(), double clock_rate = 0.0)
  {
    o.link = linkPath(name);
    link_ = o.link;
    emu_.reset(new Lms2xxEmulator(o));
    if (clock_rate > 0.0)
      emu_->setClock([clock_rate] { return clock_rate * now(); }, 0.001);
    std::string err;
    ASSERT_TRUE(emu_->start(&err)) << err;
    ASSERT_TRUE(client_.open(link_, o.baud));
  }
  void TearDown() override
  {
    client_.close();
    if (emu_)
      emu_->stop();
    EXPECT_NE(::access(link_.c_str(), F_OK), 0) << "link left behind";
  }
  std::unique_ptr<Lms2xxEmulator> emu_;
  Client client_;
  std::string link_;
};

// Timing tests: the emulator's telegram rates, counted on the wall clock.
class EmulatorTiming : public EmulatorTest
{
};

}  // namespace

TEST_F(EmulatorTest, HandshakeStatusTypeConfig)
{
  startEmulator("handshake");
  auto ev = client_.transact(makeStatusRequest(), kReplyStatus);
  ASSERT_GE(ev.size(), 2u);
  EXPECT_EQ(ev[0].type, DecodeEvent::kAck);
  const Event* b1 = findTelegram(ev, kReplyStatus);
  ASSERT_NE(b1, nullptr);
  StatusReply st;
  ASSERT_TRUE(decodeStatus(b1->view(), &st));
  EXPECT_EQ(st.baud, 9600u);
  EXPECT_EQ(st.scan_angle_deg, 180);
  EXPECT_EQ(st.resolution_centideg, 50);
  EXPECT_EQ(st.units, Units::kCm);
  EXPECT_EQ(st.measuring_mode, 0x00);
  EXPECT_EQ(st.operating_mode, kModeOnRequest);
  EXPECT_FALSE(st.permanent_baud);
  EXPECT_EQ(st.software_version, "V02.10 ");
  EXPECT_EQ(st.status, 0x10);

  ev = client_.transact(makeTypeRequest(), kReplyType);
  const Event* ba = findTelegram(ev, kReplyType);
  ASSERT_NE(ba, nullptr);
  std::string type;
  ASSERT_TRUE(decodeTypeString(ba->view(), &type));
  EXPECT_EQ(type.rfind("LMS291;S05", 0), 0u) << type;

  ev = client_.transact(makeConfigRequest(), kReplyConfig);
  const Event* f4 = findTelegram(ev, kReplyConfig);
  ASSERT_NE(f4, nullptr);
  ConfigBlock cfg;
  ASSERT_TRUE(decodeConfig(f4->view(), &cfg));
  EXPECT_EQ(cfg.units(), Units::kCm);
  EXPECT_EQ(cfg.measuringMode(), 0x00);
  EXPECT_FALSE(cfg.realTimeIndices());

  ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  const Event* bb = findTelegram(ev, kReplyVariant);
  ASSERT_NE(bb, nullptr);
  VariantReply vr;
  ASSERT_TRUE(decodeVariant(bb->view(), &vr));
  EXPECT_TRUE(vr.ok);
  EXPECT_EQ(vr.resolution_centideg, 100);
  ev = client_.transact(makeRequestValues(kValuesFullScan), kReplyValues);
  const Event* b0 = findTelegram(ev, kReplyValues);
  ASSERT_NE(b0, nullptr);
  ScanData s;
  ASSERT_TRUE(decodeScan(b0->view(), 0, &s));
  EXPECT_EQ(s.size, 181u);
  EXPECT_EQ(emu_->stats().requests, 5u);
}

TEST_F(EmulatorTest, NakOnBadCrcSilenceOnWrongAddressIncorrectCommand)
{
  startEmulator("nak");
  Frame f = makeStatusRequest();
  f.bytes[f.size - 1] ^= 0x01;
  std::vector<Event> ev;
  client_.send(f);
  client_.readFor(0.3,
                  [&](const Event& e)
                  {
                    ev.push_back(e);
                    return false;
                  });
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, DecodeEvent::kNak);

  ev.clear();
  client_.send(makeStatusRequest(7));
  client_.readFor(0.3,
                  [&](const Event& e)
                  {
                    ev.push_back(e);
                    return false;
                  });
  EXPECT_TRUE(ev.empty());

  const uint8_t bogus[] = { 0x55 };
  ev = client_.transact(encodeRequest(0, bogus, 1), kReplyIncorrect);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].type, DecodeEvent::kAck);
  EXPECT_NE(findTelegram(ev, kReplyIncorrect), nullptr);
  const uint8_t bad_sub[] = { 0x20, 0x99 };
  ev = client_.transact(encodeRequest(0, bad_sub, 2), kReplyIncorrect);
  EXPECT_NE(findTelegram(ev, kReplyIncorrect), nullptr);
  EXPECT_EQ(emu_->stats().naks, 1u);
  EXPECT_EQ(emu_->stats().incorrect, 2u);
}

TEST_F(EmulatorTest, BaudChangeAnsweredAtOldRateAndMismatchGarbles)
{
  startEmulator("baud");
  auto ev = client_.transact(makeBaudSwitch(38400), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  EXPECT_EQ(emu_->deviceBaud(), 38400u);
  // Still at 9600 on the host: nothing decodes.
  ev = client_.transact(makeStatusRequest(), kReplyStatus, 0.5);
  EXPECT_EQ(findTelegram(ev, kReplyStatus), nullptr);
  EXPECT_GT(emu_->stats().mismatched_bytes, 0u);
  ASSERT_TRUE(client_.setBaud(38400));
  client_.flushInput();
  ev = client_.transact(makeStatusRequest(), kReplyStatus);
  const Event* b1 = findTelegram(ev, kReplyStatus);
  ASSERT_NE(b1, nullptr);
  StatusReply st;
  ASSERT_TRUE(decodeStatus(b1->view(), &st));
  EXPECT_EQ(st.baud, 38400u);
  // To 500k and back to 9600.
  switchBaud(client_, 500000);
  ev = client_.transact(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(findTelegram(ev, kReplyStatus), nullptr);
  switchBaud(client_, 9600);
  EXPECT_EQ(emu_->deviceBaud(), 9600u);
}

TEST_F(EmulatorTiming, StreamingRateAt38400)
{
  startEmulator("rate38400");
  switchBaud(client_, 38400);
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  std::vector<ScanData> scans;
  const double rate = measureRate(client_, 2.0, &scans);
  const double expected = 1.0 / streamPeriod(181, 1, 38400);
  EXPECT_NEAR(expected, 10.32, 0.05);
  EXPECT_NEAR(rate, expected, 0.1 * expected);
  ASSERT_FALSE(scans.empty());
  EXPECT_EQ(scans[0].size, 181u);
  EXPECT_EQ(scans[0].count_word.units, Units::kCm);
  // Ranges are the built-in scene's.
  OrchardScene scene;
  ScanAssembler a;
  AssembledScan out;
  ASSERT_TRUE(a.add(scans.back(), &out));
  for (std::size_t i = 0; i < out.size; ++i)
  {
    const float want = scene.rayCast(out.angle_min + i * out.angle_increment);
    if (std::isinf(want))
      EXPECT_TRUE(std::isinf(out.ranges[i])) << i;
    else
      EXPECT_NEAR(out.ranges[i], want, 0.006) << i;
  }
  ev = client_.transact(makeStopContinuous(), kReplySwitchMode);
  EXPECT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
}

TEST_F(EmulatorTiming, StreamingRateAt500k)
{
  startEmulator("rate500k");
  switchBaud(client_, 500000);
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  double rate = measureRate(client_, 1.5);
  double expected = 1.0 / streamPeriod(181, 1, 500000);
  EXPECT_NEAR(expected, 75.08, 0.1);
  EXPECT_NEAR(rate, expected, 0.1 * expected);
  // 0.5 deg: 361 values, two rotations per scan.
  ev = client_.transact(makeVariant(180, 50), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  std::vector<ScanData> scans;
  rate = measureRate(client_, 1.0, &scans);
  expected = 1.0 / streamPeriod(361, 2, 500000);
  EXPECT_NEAR(expected, 37.54, 0.1);
  EXPECT_NEAR(rate, expected, 0.1 * expected);
  ASSERT_FALSE(scans.empty());
  EXPECT_EQ(scans[0].size, 361u);
  EXPECT_EQ(client_.stats().crc_errors, 0u);
}

// On a clock three times faster than wall time (simulated time at time scale 3) the
// device keeps its rate per second of that clock: 75 Hz at 500000 Bd, the wire-limited
// 10.3 Hz at 38400 Bd; in wall time the pty carries three times as many telegrams.
TEST_F(EmulatorTiming, RatePerSecondOfItsClock)
{
  const double scale = 3.0;
  startEmulator("rate_clock", EmulatorOptions(), scale);
  switchBaud(client_, 500000);
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  double expected = 1.0 / streamPeriod(181, 1, 500000);
  EXPECT_NEAR(measureRate(client_, 1.0) / scale, expected, 0.05 * expected);
  ev = client_.transact(makeStopContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  switchBaud(client_, 38400);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  expected = 1.0 / streamPeriod(181, 1, 38400);
  EXPECT_NEAR(measureRate(client_, 1.5) / scale, expected, 0.05 * expected);
  EXPECT_EQ(client_.stats().crc_errors, 0u);
}

TEST_F(EmulatorTest, InterlacedRasterSequence)
{
  startEmulator("interlaced");
  switchBaud(client_, 500000);
  auto ev = client_.transact(makeStartPartialScans(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  std::vector<ScanData> scans;
  const double rate = measureRate(client_, 0.5, &scans);
  EXPECT_NEAR(rate, 75.08, 7.5);
  ASSERT_GE(scans.size(), 12u);
  for (std::size_t i = 1; i < scans.size(); ++i)
  {
    EXPECT_TRUE(scans[i].count_word.partial);
    EXPECT_EQ(scans[i].count_word.raster, (scans[i - 1].count_word.raster + 1) % 4) << i;
    EXPECT_EQ(scans[i].size, scans[i].count_word.raster == 0 ? 181u : 180u);
  }
  ScanAssembler a(0.25);
  AssembledScan out;
  int complete = 0;
  for (const auto& s : scans)
    complete += a.add(s, &out) ? 1 : 0;
  EXPECT_GE(complete, 2);
  EXPECT_EQ(out.size, 721u);
}

TEST_F(EmulatorTest, ConfigWriteNeedsInstallationMode)
{
  startEmulator("config");
  ConfigBlock cfg;
  auto ev = client_.transact(makeConfigRequest(), kReplyConfig);
  ASSERT_NE(findTelegram(ev, kReplyConfig), nullptr);
  ASSERT_TRUE(decodeConfig(findTelegram(ev, kReplyConfig)->view(), &cfg));
  cfg.setUnits(Units::kMm);
  cfg.setRealTimeIndices(true);
  ev = client_.transact(makeConfigWrite(cfg), kReplyWriteConfig);
  ConfigWriteReply w;
  ASSERT_NE(findTelegram(ev, kReplyWriteConfig), nullptr);
  ASSERT_TRUE(decodeConfigWrite(findTelegram(ev, kReplyWriteConfig)->view(), &w));
  EXPECT_FALSE(w.accepted);
  EXPECT_EQ(w.config.units(), Units::kCm);

  ev = client_.transact(makeInstallationMode("WRONG_PW"), kReplySwitchMode);
  ModeSwitchReply m;
  ASSERT_TRUE(decodeModeSwitch(findTelegram(ev, kReplySwitchMode)->view(), &m));
  EXPECT_EQ(m.result, 0x01);
  ev = client_.transact(makeInstallationMode(), kReplySwitchMode);
  ASSERT_TRUE(decodeModeSwitch(findTelegram(ev, kReplySwitchMode)->view(), &m));
  EXPECT_TRUE(m.ok());
  ev = client_.transact(makeConfigWrite(cfg), kReplyWriteConfig);
  ASSERT_TRUE(decodeConfigWrite(findTelegram(ev, kReplyWriteConfig)->view(), &w));
  EXPECT_TRUE(w.accepted);
  EXPECT_EQ(w.config, cfg);
  ev = client_.transact(makeStopContinuous(), kReplySwitchMode);
  ev = client_.transact(makeRequestValues(kValuesFullScan), kReplyValues);
  ScanData s;
  ASSERT_TRUE(decodeScan(findTelegram(ev, kReplyValues)->view(), 0, &s));
  EXPECT_EQ(s.count_word.units, Units::kMm);
  EXPECT_TRUE(s.has_indices);
}

TEST_F(EmulatorTest, ResetGives91hThen90h)
{
  startEmulator("reset");
  switchBaud(client_, 38400);
  std::vector<Event> ev;
  client_.send(makeReset());
  client_.readFor(0.3,
                  [&](const Event& e)
                  {
                    ev.push_back(e);
                    return e.type == DecodeEvent::kTelegram && e.code() == kReplyResetAck;
                  });
  ASSERT_NE(findTelegram(ev, kReplyResetAck), nullptr);
  // The unit comes back at 9600 and says so with 90h.
  ASSERT_TRUE(client_.setBaud(9600));
  ev.clear();
  client_.readFor(2.0,
                  [&](const Event& e)
                  {
                    ev.push_back(e);
                    return e.type == DecodeEvent::kTelegram && e.code() == kReplyPowerOn;
                  });
  const Event* p = findTelegram(ev, kReplyPowerOn);
  ASSERT_NE(p, nullptr);
  std::string type;
  ASSERT_TRUE(decodeTypeString(p->view(), &type));
  EXPECT_EQ(type.rfind("LMS291", 0), 0u);
  EXPECT_EQ(emu_->deviceBaud(), 9600u);
}

TEST_F(EmulatorTest, FaultInjectionCorruptAndGarbage)
{
  EmulatorOptions o;
  o.corrupt_every = 5;
  o.garbage_every = 3;
  o.baud = 500000;
  startEmulator("faults", o);
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  ASSERT_NE(findTelegram(ev, kReplySwitchMode), nullptr);
  const double rate = measureRate(client_, 1.0);
  // 4 of 5 telegrams survive.
  EXPECT_NEAR(rate, 0.8 * 75.08, 0.15 * 75.08);
  EXPECT_GT(client_.stats().crc_errors, 5u);
  EXPECT_GT(client_.stats().bytes_discarded, 0u);
  EXPECT_GT(emu_->stats().scans_corrupted, 5u);
  EXPECT_GT(emu_->stats().garbage_bursts, 5u);
}

TEST_F(EmulatorTest, UnplugClosesAndRelinks)
{
  startEmulator("unplug");
  auto ev = client_.transact(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(findTelegram(ev, kReplyStatus), nullptr);
  const std::string before = emu_->slaveName();
  emu_->unplug(0.4);
  // The host sees a hang-up or read error, not a silent line.
  const double t0 = now();
  const bool ok = client_.readFor(1.0, [](const Event&) { return false; });
  EXPECT_FALSE(ok);
  EXPECT_LT(now() - t0, 0.5);
  client_.close();
  EXPECT_TRUE(test::waitForPath(link_, false, 0.3));  // gone while unplugged
  // Back after the unplug time.
  ASSERT_TRUE(test::waitFor([this] { return client_.open(link_, 9600); }, 2.0, 0.02));
  ev = client_.transact(makeStatusRequest(), kReplyStatus);
  EXPECT_NE(findTelegram(ev, kReplyStatus), nullptr);
  EXPECT_EQ(emu_->stats().unplugs, 1u);
}

TEST_F(EmulatorTest, TelegramTakesItsWireTime)
{
  startEmulator("wiretime");
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ASSERT_NE(findTelegram(ev, kReplyVariant), nullptr);
  // 181 values = 372 bytes, plus the ACK: 373 * 10 / 9600 = 388.5 ms on the wire.
  const double t0 = now();
  ev = client_.transact(makeRequestValues(kValuesFullScan), kReplyValues, 2.0);
  const Event* b0 = findTelegram(ev, kReplyValues);
  ASSERT_NE(b0, nullptr);
  const double wire = 373 * 10.0 / 9600.0;
  EXPECT_GT(b0->t - t0, wire * 0.9);
  EXPECT_LT(b0->t - t0, wire * 1.25);
  ASSERT_EQ(ev[0].type, DecodeEvent::kAck);
  EXPECT_LT(ev[0].t - t0, 0.06);  // ACK within 60 ms
}

TEST_F(EmulatorTest, DroppedBytesAreResynchronised)
{
  EmulatorOptions o;
  o.baud = 500000;
  o.drop_bytes = 0.0005;
  o.seed = 3;
  startEmulator("drop", o);
  auto ev = client_.transact(makeVariant(180, 100), kReplyVariant);
  ev = client_.transact(makeStartContinuous(), kReplySwitchMode);
  std::vector<ScanData> scans;
  const double rate = measureRate(client_, 1.0, &scans);
  // About 17 % of 372-byte telegrams lose a byte; the rest decode.
  EXPECT_GT(rate, 0.6 * 75.08);
  EXPECT_LT(rate, 0.95 * 75.08);
  EXPECT_GT(emu_->stats().bytes_dropped, 0u);
  EXPECT_GT(client_.stats().crc_errors + client_.stats().bad_lengths + client_.stats().resyncs, 0u);
  for (const auto& sc : scans)
    EXPECT_EQ(sc.size, 181u);
}

TEST(OrchardSceneTest, RaysHitTrunks)
{
  OrchardScene s;
  // Straight ahead along the lane: nothing within the rows.
  EXPECT_TRUE(std::isinf(s.rayCast(0.0)));
  // Towards the first trunk ahead on the left, (0.5, 1.5).
  const double a = std::atan2(1.5, 0.5);
  EXPECT_NEAR(s.rayCast(a), std::hypot(0.5, 1.5) - 0.08, 1e-3);
  EXPECT_NEAR(s.rayCast(-a), std::hypot(0.5, 1.5) - 0.08, 1e-3);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
