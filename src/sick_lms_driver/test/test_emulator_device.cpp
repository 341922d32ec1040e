/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The emulator's DeviceModel and WirePacer without a pty, on an injected timeline:
 * bytes in, paced bytes out. Answers and their wire time, NAK, silence, 92h, the
 * baud switch after the A0h, garbling on a rate mismatch, the scan stream's rate
 * and rasters, installation mode and 77h, reset and 90h, the unplug schedule, and
 * bytes a full line refuses delivered late.
 */
#include "sick_lms_driver/emulator_device.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/scan_timing.h"
#include "test_util.h"

using namespace sick_lms_driver;
using test::Event;
using test::findTelegram;

namespace
{
/// The host end of the line: takes up to @c capacity bytes per write.
struct BufferEnd : WireEnd
{
  std::vector<uint8_t> bytes;
  uint32_t baud = 9600;
  std::size_t capacity = static_cast<std::size_t>(-1);
  std::size_t write(const uint8_t* b, std::size_t n) override
  {
    const std::size_t k = std::min(n, capacity);
    bytes.insert(bytes.end(), b, b + k);
    return k;
  }
  uint32_t hostBaud() const override { return baud; }
};

/// A device on a virtual clock, and a host decoding what it sends.
class DeviceBench
{
public:
  explicit DeviceBench(EmulatorOptions opt = EmulatorOptions()) : opt_(opt), device_(opt_, counters_)
  {
    end_.baud = static_cast<uint32_t>(opt_.baud);
    device_.start(t_);
  }

  /// Sends @p f from the host (at the host's rate) at the current virtual time.
  void send(const Frame& f)
  {
    host_.setRequestPending(true);
    device_.receive(f.data(), f.size, end_.baud, t_);
  }

  /// Runs the device and its line until virtual time @p until [s], in 0.5 ms steps.
  void runUntil(double until)
  {
    while (t_ < until)
    {
      t_ += 0.0005;
      device_.tick(t_);
      const std::size_t before = end_.bytes.size();
      device_.pump(t_, end_);
      decode(before);
    }
  }

  /// Sends @p f and runs until a telegram with @p code arrived or @p timeout [s] passed.
  const Event* ask(const Frame& f, uint8_t code, double timeout = 1.0)
  {
    events_.clear();
    send(f);
    const double end = t_ + timeout;
    while (t_ < end && findTelegram(events_, code) == nullptr)
      runUntil(t_ + 0.001);
    return findTelegram(events_, code);
  }

  /// Switches device and host to @p baud [Bd] the way a host does.
  void switchBaud(uint32_t baud)
  {
    ASSERT_NE(ask(makeBaudSwitch(baud), kReplySwitchMode), nullptr);
    setHostBaud(baud);
  }

  void setHostBaud(uint32_t baud)
  {
    end_.baud = baud;
    host_.clear();
  }

  double now() const { return t_; }
  std::vector<Event>& events() { return events_; }
  DeviceModel& device() { return device_; }
  BufferEnd& end() { return end_; }
  EmulatorStats stats() const { return counters_.snapshot(); }
  const DecoderStats& hostStats() const { return host_.stats(); }

private:
  void decode(std::size_t from)
  {
    host_.feedAll(end_.bytes.data() + from, end_.bytes.size() - from,
                  [this](DecodeEvent ev, const TelegramView& v)
                  {
                    Event e{ ev, {}, t_ };
                    if (ev == DecodeEvent::kTelegram)
                      e.bytes.assign(v.bytes(), v.bytes() + v.size());
                    events_.push_back(e);
                  });
  }

  EmulatorOptions opt_;
  EmulatorCounters counters_;
  DeviceModel device_;
  BufferEnd end_;
  TelegramDecoder host_{ DecoderRole::kHost, 0 };
  std::vector<Event> events_;
  double t_ = 100.0;
};

int countScans(const std::vector<Event>& ev, double from, double to)
{
  return static_cast<int>(std::count_if(ev.begin(), ev.end(),
                                        [&](const Event& e) {
                                          return e.type == DecodeEvent::kTelegram && e.code() == kReplyValues &&
                                                 e.t >= from && e.t < to;
                                        }));
}

TEST(EmulatorDevice, StatusIsAckedThenAnsweredInItsWireTime)
{
  DeviceBench b;
  const double t0 = b.now();
  const Event* b1 = b.ask(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(b1, nullptr);
  ASSERT_GE(b.events().size(), 2u);
  EXPECT_EQ(b.events()[0].type, DecodeEvent::kAck);
  StatusReply st;
  ASSERT_TRUE(decodeStatus(b1->view(), &st));
  EXPECT_EQ(st.baud, 9600u);
  EXPECT_EQ(st.scan_angle_deg, 180);
  EXPECT_EQ(st.resolution_centideg, 50);
  EXPECT_EQ(st.units, Units::kCm);
  EXPECT_EQ(st.operating_mode, kModeOnRequest);
  EXPECT_EQ(st.status, DeviceModel::statusByte());
  // ACK and the whole B1h at 10 bits per byte at 9600 Bd; the pacer writes up to 2 ms of
  // line time ahead, and the bench steps 0.5 ms.
  const double wire = (1 + b1->bytes.size()) * byteTime(9600);
  EXPECT_GE(b1->t - t0, wire - 0.002 - byteTime(9600));
  EXPECT_LE(b1->t - t0, wire + 0.0005);
  EXPECT_LT(b.events()[0].t - t0, 0.003);
  EXPECT_EQ(b.stats().requests, 1u);
}

TEST(EmulatorDevice, NakOnBadCrcSilenceOnAnotherAddressIncorrectCommand)
{
  DeviceBench b;
  Frame f = makeStatusRequest();
  f.bytes[f.size - 1] ^= 0x01;
  b.send(f);
  b.runUntil(b.now() + 0.1);
  ASSERT_EQ(b.events().size(), 1u);
  EXPECT_EQ(b.events()[0].type, DecodeEvent::kNak);
  b.events().clear();
  b.send(makeStatusRequest(7));
  b.runUntil(b.now() + 0.3);
  EXPECT_TRUE(b.events().empty());
  const uint8_t bogus[] = { 0x55 };
  EXPECT_NE(b.ask(encodeRequest(0, bogus, 1), kReplyIncorrect), nullptr);
  EXPECT_EQ(b.stats().naks, 1u);
  EXPECT_EQ(b.stats().incorrect, 1u);
}

TEST(EmulatorDevice, BaudSwitchesAsTheLastByteOfTheA0hLeaves)
{
  DeviceBench b;
  b.send(makeBaudSwitch(38400));
  // ACK, then A0h 00 in a 9-byte frame: 10 bytes at 9600 Bd.
  bool switched_early = false;
  std::size_t bytes_at_switch = 0;
  for (int i = 0; i < 400 && b.device().baud() == 9600; ++i)
  {
    b.runUntil(b.now() + 0.0005);
    switched_early = switched_early || (b.device().baud() != 9600 && b.end().bytes.size() < 9);
    bytes_at_switch = b.end().bytes.size();
  }
  EXPECT_EQ(b.device().baud(), 38400u);
  EXPECT_FALSE(switched_early);
  EXPECT_EQ(bytes_at_switch, 10u) << "the rate changes with the last byte of the answer";
  ASSERT_NE(findTelegram(b.events(), kReplySwitchMode), nullptr) << "the A0h came at the old rate";
  EXPECT_EQ(b.stats().baud_switches, 1u);
}

TEST(EmulatorDevice, RateMismatchGarblesBothDirections)
{
  DeviceBench b;
  b.setHostBaud(38400);  // device still at 9600
  EXPECT_EQ(b.ask(makeStatusRequest(), kReplyStatus, 0.5), nullptr);
  EXPECT_GT(b.stats().mismatched_bytes, 0u);
  EXPECT_EQ(b.stats().requests, 0u);
  // Output too: the device answers a request that arrived clean, the host cannot read it.
  b.setHostBaud(9600);
  b.send(makeTypeRequest());
  b.setHostBaud(38400);
  b.runUntil(b.now() + 0.5);
  EXPECT_EQ(findTelegram(b.events(), kReplyType), nullptr);
  EXPECT_EQ(b.stats().requests, 1u);
}

TEST(EmulatorDevice, StreamRateIsTheNativeOrLineRateOnTheDevicesTimeline)
{
  for (uint32_t baud : { 38400u, 500000u })
  {
    DeviceBench b;
    b.switchBaud(baud);
    ASSERT_NE(b.ask(makeVariant(180, 100), kReplyVariant), nullptr);
    ASSERT_NE(b.ask(makeStartContinuous(), kReplySwitchMode), nullptr);
    EXPECT_EQ(b.device().stream(), StreamMode::kFull);
    EXPECT_EQ(b.device().operatingMode(), kModeContinuous);
    const double t0 = b.now() + 0.5;
    b.runUntil(t0 + 2.0);
    const double rate = countScans(b.events(), t0, t0 + 2.0) / 2.0;
    // min(native rate, line rate): one rotation (75.08 Hz), or the 372-byte frame's wire time.
    EXPECT_NEAR(rate, 1.0 / streamPeriod(181, 1, baud), 0.6) << baud;
    EXPECT_EQ(b.hostStats().crc_errors, 0u);
  }
}

TEST(EmulatorDevice, InterlacedRastersInTurn)
{
  DeviceBench b;
  b.switchBaud(500000);
  ASSERT_NE(b.ask(makeStartPartialScans(), kReplySwitchMode), nullptr);
  b.events().clear();
  b.runUntil(b.now() + 0.3);
  std::vector<ScanData> scans;
  for (const Event& e : b.events())
  {
    ScanData s;
    if (e.type == DecodeEvent::kTelegram && decodeScan(e.view(), 0, &s))
      scans.push_back(s);
  }
  ASSERT_GE(scans.size(), 16u);
  for (std::size_t i = 1; i < scans.size(); ++i)
  {
    EXPECT_TRUE(scans[i].count_word.partial);
    EXPECT_EQ(scans[i].count_word.raster, (scans[i - 1].count_word.raster + 1) % 4) << i;
    EXPECT_EQ(scans[i].size, scans[i].count_word.raster == 0 ? 181u : 180u);
  }
}

TEST(EmulatorDevice, UnitsAreWrittenOnlyInInstallationMode)
{
  DeviceBench b;
  ConfigBlock cfg = b.device().config();
  cfg.setUnits(Units::kMm);
  ConfigWriteReply w;
  const Event* f7 = b.ask(makeConfigWrite(cfg), kReplyWriteConfig);
  ASSERT_NE(f7, nullptr);
  ASSERT_TRUE(decodeConfigWrite(f7->view(), &w));
  EXPECT_FALSE(w.accepted);
  EXPECT_EQ(b.device().config().units(), Units::kCm);
  ASSERT_NE(b.ask(makeInstallationMode(), kReplySwitchMode), nullptr);
  EXPECT_EQ(b.device().operatingMode(), kModeInstallation);
  f7 = b.ask(makeConfigWrite(cfg), kReplyWriteConfig);
  ASSERT_NE(f7, nullptr);
  ASSERT_TRUE(decodeConfigWrite(f7->view(), &w));
  EXPECT_TRUE(w.accepted);
  EXPECT_EQ(b.device().config().units(), Units::kMm);
  ASSERT_NE(b.ask(makeStopContinuous(), kReplySwitchMode), nullptr);
  EXPECT_EQ(b.device().operatingMode(), kModeOnRequest);
}

TEST(EmulatorDevice, ResetAnswers91hThen90hHalfASecondLaterAt9600)
{
  DeviceBench b;
  b.switchBaud(38400);
  ASSERT_NE(b.ask(makeReset(), kReplyResetAck), nullptr);
  const double t91 = b.now();
  b.setHostBaud(9600);
  const Event* p = nullptr;
  while (p == nullptr && b.now() < t91 + 2.0)
  {
    b.runUntil(b.now() + 0.01);
    p = findTelegram(b.events(), kReplyPowerOn);
  }
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->t - t91, 0.5 + p->bytes.size() * byteTime(9600), 0.02);
  EXPECT_EQ(b.device().baud(), 9600u);
}

TEST(EmulatorDevice, UnplugScheduleAndRequests)
{
  EmulatorOptions opt;
  opt.unplug_at = 2.0;
  opt.unplug_for = 1.5;
  DeviceBench b(opt);
  const double t0 = b.now();
  EXPECT_DOUBLE_EQ(b.device().nextUnplugAt(), t0 + 2.0);
  EXPECT_LT(b.device().takeUnplug(t0 + 1.9), 0.0);
  EXPECT_DOUBLE_EQ(b.device().takeUnplug(t0 + 2.0), 1.5);
  EXPECT_LT(b.device().takeUnplug(t0 + 5.0), 0.0) << "the scheduled unplug happens once";
  EXPECT_TRUE(std::isinf(b.device().nextUnplugAt()));
  b.device().requestUnplug(0.3);
  EXPECT_DOUBLE_EQ(b.device().takeUnplug(t0 + 5.0), 0.3);
  EXPECT_LT(b.device().takeUnplug(t0 + 5.0), 0.0);
}

TEST(WirePacer, BytesAFullLineRefusesAreDeliveredLateNotLost)
{
  EmulatorOptions opt;
  opt.baud = 500000;
  DeviceBench b(opt);
  b.end().capacity = 7;  // a pty buffer that takes a few bytes per write
  const Event* b1 = b.ask(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(b1, nullptr);
  EXPECT_EQ(b.hostStats().crc_errors, 0u);
  EXPECT_EQ(b.hostStats().bytes_discarded, 0u);
}

TEST(WirePacer, ARequestPreemptsStreamDataNotYetStarted)
{
  EmulatorOptions opt;
  opt.baud = 38400;
  DeviceBench b(opt);
  ASSERT_NE(b.ask(makeVariant(180, 100), kReplyVariant), nullptr);
  ASSERT_NE(b.ask(makeStartContinuous(), kReplySwitchMode), nullptr);
  b.runUntil(b.now() + 0.5);
  // While scans stream, a status request is answered within a frame time, never after a queue of scans.
  const double t0 = b.now();
  const Event* b1 = b.ask(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(b1, nullptr);
  EXPECT_LT(b1->t - t0, (scanFrameBytes(181) + 1 + b1->bytes.size()) * byteTime(38400) + 0.003);
  EXPECT_EQ(b.hostStats().crc_errors, 0u);
}

}  // namespace

TEST(DeviceModel, StatusFlagsSetAtStartAndAtRunTimeReachEveryReply)
{
  EmulatorOptions opt;
  opt.status_flags = 0x80;
  DeviceBench b(opt);
  const Event* r = b.ask(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->view().status(), 0x90);
  b.device().setStatusFlags(0x40 | 0x20);  // bit 5 is the unit's RESTART input, not a fault: ignored
  r = b.ask(makeStatusRequest(), kReplyStatus);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->view().status(), 0x50);
}

TEST(DeviceModel, RefusedBaudIsAnsweredNotPossibleAndTheRateKept)
{
  EmulatorOptions opt;
  opt.refuse_baud = 500000;
  DeviceBench b(opt);
  const Event* r = b.ask(makeBaudSwitch(500000), kReplySwitchMode);
  ASSERT_NE(r, nullptr);
  ModeSwitchReply m;
  ASSERT_TRUE(decodeModeSwitch(r->view(), &m));
  EXPECT_FALSE(m.ok());
  b.runUntil(b.now() + 0.1);
  EXPECT_EQ(b.device().baud(), 9600u);
  // Other rates still switch.
  ASSERT_NE(b.ask(makeBaudSwitch(38400), kReplySwitchMode), nullptr);
  b.runUntil(b.now() + 0.1);
  EXPECT_EQ(b.device().baud(), 38400u);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
