/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * ConnectSequence on a real LmsLink against the emulator core: a fresh unit found
 * and configured, the stream started; a stop before or during the sequence; a
 * missing port; a unit that never answers. Backoff's pauses.
 */
#include "sick_lms_driver/connect_sequence.h"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/emulator.h"
#include "test_util.h"

using namespace sick_lms_driver;

namespace
{
/// Records what the link and the sequence report.
struct Recorder : LinkListener, ConnectObserver
{
  DeviceFacts facts;
  int facts_updates = 0;
  bool configuring = false;
  std::vector<bool> stream_starts;
  uint8_t measuring_mode = 0xFF;
  std::vector<std::string> errors;

  void onStatusByte(uint8_t) override {}
  void onTelegram(const TelegramView&, LmsLink::Clock::time_point) override {}
  void onDecoderStats(const DecoderStats&) override {}
  void onRequestTimeout() override {}
  void onError(const std::string& e) override { errors.push_back(e); }
  void onFacts(const DeviceFacts& f) override
  {
    facts = f;
    ++facts_updates;
  }
  void onConfiguring() override { configuring = true; }
  void onStreamStart(bool starting, uint8_t mode) override
  {
    stream_starts.push_back(starting);
    measuring_mode = mode;
  }
};

class ConnectTest : public ::testing::Test
{
protected:
  void startEmulator(EmulatorOptions opt = EmulatorOptions())
  {
    opt.link = link_path_;
    emu_.reset(new Lms2xxEmulator(opt));
    std::string err;
    ASSERT_TRUE(emu_->start(&err)) << err;
  }
  void TearDown() override
  {
    link_.close();
    if (emu_)
      emu_->stop();
  }

  std::string link_path_ = test::uniquePath("connect");
  std::unique_ptr<Lms2xxEmulator> emu_;
  LmsDriverConfig cfg_;
  StopSignal stop_;
  Recorder rec_;
  LmsLink link_{ 0, stop_, rec_ };
};

TEST_F(ConnectTest, FreshUnitIsFoundSwitchedConfiguredAndStreams)
{
  startEmulator();
  cfg_.port = link_path_;
  cfg_.baud = 38400;
  ConnectSequence seq(cfg_, link_, stop_, rec_);
  EXPECT_EQ(seq.connect(), Outcome::kOk) << (rec_.errors.empty() ? "" : rec_.errors.back());
  EXPECT_TRUE(rec_.configuring);
  EXPECT_EQ(rec_.stream_starts, std::vector<bool>{ true });
  EXPECT_EQ(rec_.measuring_mode, 0x00);
  EXPECT_EQ(rec_.facts.baud, 38400);
  EXPECT_EQ(rec_.facts.type.rfind("LMS291", 0), 0u) << rec_.facts.type;
  EXPECT_EQ(rec_.facts.angle, 180);
  EXPECT_DOUBLE_EQ(rec_.facts.resolution, 1.0);
  EXPECT_EQ(rec_.facts.units, Units::kCm);
  EXPECT_FALSE(rec_.facts.permanent_baud);
  EXPECT_EQ(emu_->deviceBaud(), 38400u);
  EXPECT_EQ(emu_->stats().baud_switches, 1u);
  EXPECT_TRUE(rec_.errors.empty());
  // The unit streams: telegrams arrive without a request.
  EXPECT_TRUE(test::waitFor([this] { return emu_->stats().scans_sent >= 2; }, 2.0));
}

TEST_F(ConnectTest, InterlacedStartFrameOnlyFor180At025)
{
  cfg_.resolution = 0.25;
  ConnectSequence quarter(cfg_, link_, stop_, rec_);
  EXPECT_EQ(quarter.startFrame().bytes[5], kModePartialScans);
  cfg_.resolution = 0.5;
  ConnectSequence half(cfg_, link_, stop_, rec_);
  EXPECT_EQ(half.startFrame().bytes[5], kModeContinuous);
}

TEST_F(ConnectTest, StopRequestedEndsTheSequenceWithStopping)
{
  startEmulator();
  cfg_.port = link_path_;
  stop_.request();
  ConnectSequence seq(cfg_, link_, stop_, rec_);
  const auto t0 = test::Steady::now();
  EXPECT_EQ(seq.connect(), Outcome::kStopping);
  EXPECT_LT(test::secondsSince(t0), 0.5);
  EXPECT_TRUE(rec_.errors.empty()) << "a stop is not an error: " << rec_.errors.front();
  EXPECT_EQ(emu_->stats().requests, 0u);
}

TEST_F(ConnectTest, StopDuringBaudDetectionEndsItPromptly)
{
  EmulatorOptions opt;
  opt.baud = 500000;  // probed last
  startEmulator(opt);
  cfg_.port = link_path_;
  ConnectSequence seq(cfg_, link_, stop_, rec_);
  std::thread stopper(
      [this]
      {
        test::waitFor([this] { return emu_->stats().mismatched_bytes > 0; }, 2.0);
        stop_.request();
      });
  const auto t0 = test::Steady::now();
  const Outcome o = seq.connect();
  stopper.join();
  EXPECT_EQ(o, Outcome::kStopping);
  EXPECT_LT(test::secondsSince(t0), 2.0);
  EXPECT_FALSE(rec_.configuring);
}

TEST_F(ConnectTest, MissingPortIsDeviceLost)
{
  cfg_.port = test::uniquePath("absent");
  ConnectSequence seq(cfg_, link_, stop_, rec_);
  EXPECT_EQ(seq.connect(), Outcome::kDeviceLost);
  ASSERT_EQ(rec_.errors.size(), 1u);
  EXPECT_NE(rec_.errors[0].find("cannot open"), std::string::npos) << rec_.errors[0];
}

TEST_F(ConnectTest, SilentUnitTimesOutAtEveryRate)
{
  startEmulator();
  cfg_.port = link_path_;
  cfg_.address = 5;  // the unit (address 0) ignores frames for another address
  LmsLink link(5, stop_, rec_);
  ConnectSequence seq(cfg_, link, stop_, rec_);
  EXPECT_EQ(seq.connect(), Outcome::kTimeout);
  ASSERT_FALSE(rec_.errors.empty());
  EXPECT_EQ(rec_.errors.back(), "no reply from the device at any baud rate");
  EXPECT_EQ(rec_.facts_updates, 0);
  EXPECT_EQ(emu_->stats().requests, 0u);
}

TEST(Backoff, DoublesToTheLongestAndRestartsAfterAStream)
{
  Backoff b(0.1, 0.5);
  EXPECT_DOUBLE_EQ(b.next(false), 0.1);
  EXPECT_DOUBLE_EQ(b.next(false), 0.2);
  EXPECT_DOUBLE_EQ(b.next(false), 0.4);
  EXPECT_DOUBLE_EQ(b.next(false), 0.5);
  EXPECT_DOUBLE_EQ(b.next(false), 0.5);
  EXPECT_DOUBLE_EQ(b.next(true), 0.1);
  EXPECT_DOUBLE_EQ(b.next(false), 0.2);
}

}  // namespace

TEST_F(ConnectTest, RefusedSwitchFallsBackToTheNextLowerRateAfterBaudAttempts)
{
  EmulatorOptions opt;
  opt.refuse_baud = 500000;
  startEmulator(opt);
  cfg_.port = link_path_;
  cfg_.baud = 500000;
  cfg_.baud_attempts = 3;
  ConnectSequence seq(cfg_, link_, stop_, rec_);
  // Three refused switches, each ending the attempt; the third moves the target.
  for (int i = 1; i <= 3; ++i)
  {
    EXPECT_EQ(seq.targetBaud(), 500000) << "attempt " << i;
    EXPECT_NE(seq.connect(), Outcome::kOk) << "attempt " << i;
    EXPECT_EQ(rec_.facts.baud_switch_failures, i);
    link_.close();
  }
  EXPECT_EQ(seq.targetBaud(), 38400);
  EXPECT_EQ(rec_.facts.target_baud, 38400);
  EXPECT_NE(rec_.errors.back().find("falling back to 38400 Bd"), std::string::npos) << rec_.errors.back();
  EXPECT_EQ(seq.connect(), Outcome::kOk) << rec_.errors.back();
  EXPECT_EQ(rec_.facts.baud, 38400);
  EXPECT_EQ(emu_->deviceBaud(), 38400u);
  EXPECT_EQ(emu_->stats().baud_switches, 1u);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
