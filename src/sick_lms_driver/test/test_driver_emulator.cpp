/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * LmsDriver (no ROS) against the emulator core on a pty: baud detection and switch,
 * ranges of the built-in scene, rates, units write, faults, unplug/replug, shutdown,
 * and a driver thread that allocates nothing per telegram while it streams.
 */
#include "sick_lms_driver/emulator.h"
#include "sick_lms_driver/lms_driver.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "test_util.h"

using namespace sick_lms_driver;
using sick_lms_driver::test::waitFor;

namespace
{
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return test::secondsSince(t0); }

/// Collects scans from the driver thread.
struct Sink
{
  std::mutex m;
  std::vector<LmsScan> scans;
  std::vector<Clock::time_point> times;
  void operator()(const LmsScan& s)
  {
    std::lock_guard<std::mutex> l(m);
    scans.push_back(s);
    times.push_back(Clock::now());
  }
  std::size_t count()
  {
    std::lock_guard<std::mutex> l(m);
    return scans.size();
  }
  LmsScan last()
  {
    std::lock_guard<std::mutex> l(m);
    return scans.back();
  }
  /// Scans received in [t0, t1].
  std::size_t countBetween(Clock::time_point t0, Clock::time_point t1)
  {
    std::lock_guard<std::mutex> l(m);
    std::size_t n = 0;
    for (auto t : times)
      n += (t >= t0 && t <= t1) ? 1 : 0;
    return n;
  }
};

class DriverEmulatorTest : public ::testing::Test
{
protected:
  void startEmulator(EmulatorOptions opt)
  {
    opt.link = link_;
    emu_.reset(new Lms2xxEmulator(opt));
    std::string err;
    ASSERT_TRUE(emu_->start(&err)) << err;
  }
  void startDriver(LmsDriverConfig cfg)
  {
    cfg.port = link_;
    driver_.reset(new LmsDriver(cfg, [this](const LmsScan& s) { sink_(s); }));
    driver_->start();
  }
  void TearDown() override
  {
    if (driver_)
      driver_->stop();
    if (emu_)
      emu_->stop();
  }
  /// Ranges of the built-in scene at the scan's angles, quantised like the device.
  void expectSceneRanges(const LmsScan& s, double metres_per_count)
  {
    OrchardScene scene;
    std::size_t finite = 0;
    for (std::size_t i = 0; i < s.ranges.size(); ++i)
    {
      const double a = s.angle_min + i * s.angle_increment;
      const float want = scene.rayCast(a);
      const float got = s.ranges[i];
      if (!std::isfinite(want) || want >= LmsDriver::rangeMax(metres_per_count > 0.005 ? Units::kCm : Units::kMm))
      {
        EXPECT_TRUE(std::isinf(got) && got > 0) << "beam " << i << " at " << a << " rad: " << got;
        continue;
      }
      ++finite;
      EXPECT_NEAR(got, want, metres_per_count * 1.01) << "beam " << i << " at " << a << " rad";
    }
    EXPECT_GT(finite, s.ranges.size() / 6) << "the scene should return the trunks";
  }

  std::string link_ = test::uniquePath("drv");
  std::unique_ptr<Lms2xxEmulator> emu_;
  std::unique_ptr<LmsDriver> driver_;
  Sink sink_;
};

// Timing tests: rates, reconnect and stop times of the driver against the
// emulator, counted on the wall clock (the real line's pace).
class DriverEmulatorTiming : public DriverEmulatorTest
{
};

TEST_F(DriverEmulatorTiming, DetectsBaudSwitchesTo38400AndStreamsTheSceneAtTheLinkRate)
{
  EmulatorOptions opt;  // powered-on unit at 9600 Bd
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  auto t0 = Clock::now();
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 3; }, 5.0)) << driver_->status().last_error;
  const double startup = since(t0);
  EXPECT_LT(startup, 3.0);
  EXPECT_EQ(emu_->deviceBaud(), 38400u);

  LmsScan s = sink_.last();
  ASSERT_EQ(s.ranges.size(), 181u);
  EXPECT_NEAR(s.angle_min, -M_PI / 2, 1e-6);
  EXPECT_NEAR(s.angle_increment, M_PI / 180.0, 1e-6);
  EXPECT_NEAR(s.scan_time, 0.01332, 1e-9);
  EXPECT_NEAR(s.time_increment, 0.01332 / 360.0, 1e-12);
  EXPECT_NEAR(s.range_max, 81.82, 0.01);
  expectSceneRanges(s, 0.01);

  LmsDriverStatus st = driver_->status();
  EXPECT_EQ(st.state, DriverState::kStreaming);
  EXPECT_EQ(st.baud, 38400);
  EXPECT_EQ(st.type.rfind("LMS291", 0), 0u) << st.type;
  EXPECT_EQ(st.angle, 180);
  EXPECT_DOUBLE_EQ(st.resolution, 1.0);
  EXPECT_EQ(st.units, Units::kCm);
  EXPECT_TRUE(st.status_valid);
  EXPECT_EQ(st.device_status, 0x10);
  EXPECT_EQ(st.crc_errors, 0u);
  EXPECT_EQ(st.reconnects, 0u);

  // Rate over two seconds: whole scans only, bounded by the 38400 Bd line.
  auto a = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double rate = sink_.countBetween(a, Clock::now()) / 2.0;
  const double bound = expectedRate(180, 1.0, 38400);
  EXPECT_NEAR(bound, 10.32, 0.05);
  EXPECT_LE(rate, bound * 1.05);
  EXPECT_GE(rate, bound * 0.75);
  std::printf("[ rate     ] 38400 Bd 180/1: %.2f Hz (link bound %.2f Hz), first scan after %.2f s\n", rate, bound,
              startup);
}

TEST_F(DriverEmulatorTiming, StreamsAt500kAtTheNativeRate)
{
  EmulatorOptions opt;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 5; }, 5.0)) << driver_->status().last_error;
  auto a = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double rate = static_cast<double>(sink_.countBetween(a, Clock::now()));
  EXPECT_NEAR(expectedRate(180, 1.0, 500000), 75.08, 0.05);
  EXPECT_GT(rate, 65.0);
  EXPECT_LT(rate, 80.0);
  std::printf("[ rate     ] 500000 Bd 180/1: %.1f Hz\n", rate);
  expectSceneRanges(sink_.last(), 0.01);
  EXPECT_EQ(driver_->status().baud, 500000);
}

TEST_F(DriverEmulatorTest, WritesMillimetreUnitsAndSetsThe100DegreeVariant)
{
  EmulatorOptions opt;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  cfg.angle = 100;
  cfg.resolution = 0.5;
  cfg.units = Units::kMm;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 3; }, 8.0)) << driver_->status().last_error;
  LmsScan s = sink_.last();
  ASSERT_EQ(s.ranges.size(), 201u);
  EXPECT_NEAR(s.angle_min, -50.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(s.angle_increment, 0.5 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(s.scan_time, 2 * 0.01332, 1e-9);
  EXPECT_EQ(s.time_increment, 0.0);
  EXPECT_NEAR(s.range_max, 8.182, 0.001);
  expectSceneRanges(s, 0.001);
  LmsDriverStatus st = driver_->status();
  EXPECT_EQ(st.units, Units::kMm);
  EXPECT_EQ(st.angle, 100);
  EXPECT_DOUBLE_EQ(st.resolution, 0.5);
}

TEST_F(DriverEmulatorTiming, HalfDegreeFullScansAndQuarterDegreeInterlacedScansAtTheirRates)
{
  EmulatorOptions opt;
  startEmulator(opt);
  for (double res : { 0.5, 0.25 })
  {
    LmsDriverConfig cfg;
    cfg.baud = 500000;
    cfg.resolution = res;
    sink_.scans.clear();
    sink_.times.clear();
    driver_.reset();
    startDriver(cfg);
    ASSERT_TRUE(waitFor([&] { return sink_.count() >= 3; }, 6.0)) << res << ": " << driver_->status().last_error;
    auto a = Clock::now();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const double rate = static_cast<double>(sink_.countBetween(a, Clock::now()));
    LmsScan s = sink_.last();
    const int rotations = res == 0.5 ? 2 : 4;
    ASSERT_EQ(s.ranges.size(), static_cast<std::size_t>(180 / res + 1));
    EXPECT_NEAR(s.angle_min, -M_PI / 2, 1e-6);
    EXPECT_NEAR(s.angle_increment, res * M_PI / 180.0, 1e-6);
    EXPECT_NEAR(s.scan_time, rotations * 0.01332, 1e-9);
    EXPECT_EQ(s.time_increment, 0.0);
    expectSceneRanges(s, 0.01);
    EXPECT_GT(rate, 75.08 / rotations * 0.8) << res;
    EXPECT_LT(rate, 75.08 / rotations * 1.1) << res;
    EXPECT_EQ(usesInterlaced(180, res), res == 0.25);
    std::printf("[ rate     ] 500000 Bd 180/%.2f: %.1f Hz\n", res, rate);
    driver_->stop();
  }
}

TEST_F(DriverEmulatorTiming, CorruptCrcsAreCountedAndTheRateHolds)
{
  EmulatorOptions opt;
  opt.corrupt_every = 4;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 5; }, 5.0)) << driver_->status().last_error;
  auto a = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double rate = static_cast<double>(sink_.countBetween(a, Clock::now()));
  LmsDriverStatus st = driver_->status();
  EXPECT_GT(st.crc_errors, 10u);
  EXPECT_EQ(st.reconnects, 0u);
  EXPECT_GT(rate, 75.0 * 0.75 * 0.8);  // every 4th scan lost
  EXPECT_EQ(st.state, DriverState::kStreaming);
}

TEST_F(DriverEmulatorTest, GarbageIsSkippedWithoutLosingTheStream)
{
  EmulatorOptions opt;
  opt.garbage_every = 3;
  opt.seed = 42;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 20; }, 6.0)) << driver_->status().last_error;
  LmsDriverStatus st = driver_->status();
  EXPECT_GT(st.bytes_discarded, 0u);
  EXPECT_EQ(st.state, DriverState::kStreaming);
  expectSceneRanges(sink_.last(), 0.01);
}

TEST_F(DriverEmulatorTiming, ReconnectTimingWithinTwoSecondsOfReplug)
{
  EmulatorOptions opt;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 3; }, 5.0)) << driver_->status().last_error;
  const double unplug_s = 1.0;
  emu_->unplug(unplug_s);
  const auto unplugged = Clock::now();
  ASSERT_TRUE(waitFor([&] { return driver_->status().state != DriverState::kStreaming; }, 1.0))
      << "the loss went unnoticed";
  const double noticed = since(unplugged);
  const std::size_t before = sink_.count();
  const auto replugged =
      unplugged + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(unplug_s));
  ASSERT_TRUE(waitFor([&] { return sink_.count() > before; }, unplug_s + 3.0)) << driver_->status().last_error;
  const double back = std::chrono::duration<double>(Clock::now() - replugged).count();
  EXPECT_LT(back, 2.0);
  LmsDriverStatus st = driver_->status();
  EXPECT_EQ(st.reconnects, 1u);
  EXPECT_EQ(st.connection_losses, 1u);
  EXPECT_EQ(st.state, DriverState::kStreaming);
  EXPECT_GE(st.seconds_since_scan, 0.0);
  EXPECT_LT(st.seconds_since_scan, 0.5);
  std::printf("[ reconnect] loss noticed after %.3f s; scans again %.3f s after replug\n", noticed, back);
}

TEST_F(DriverEmulatorTiming, StopTimingIsPromptInEveryState)
{
  // No device at all: stop while the driver backs off and retries.
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return !driver_->status().last_error.empty(); }, 2.0)) << "no failed attempt";
  EXPECT_EQ(driver_->status().state == DriverState::kStreaming, false);
  auto t0 = Clock::now();
  driver_->stop();
  EXPECT_LT(since(t0), 1.0);

  // While streaming.
  EmulatorOptions opt;
  startEmulator(opt);
  driver_.reset();
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 2; }, 5.0));
  t0 = Clock::now();
  driver_->stop();
  EXPECT_LT(since(t0), 1.0);
  EXPECT_EQ(driver_->status().state, DriverState::kStopped);
  EXPECT_EQ(driver_->status().connection_losses, 0u) << "a clean stop is not a loss";

  // During baud detection (device at a rate the driver tries last).
  emu_->stop();
  opt.baud = 500000;
  startEmulator(opt);
  driver_.reset();
  startDriver(cfg);
  // Probing: the first probes at other rates reach the unit as garbage.
  ASSERT_TRUE(waitFor([&] { return emu_->stats().mismatched_bytes > 0; }, 2.0));
  EXPECT_EQ(driver_->status().state, DriverState::kConnecting);
  t0 = Clock::now();
  driver_->stop();
  EXPECT_LT(since(t0), 1.0);
}

TEST_F(DriverEmulatorTest, FindsADeviceLeftAt500k)
{
  EmulatorOptions opt;
  opt.baud = 500000;  // a unit left at 500 kBd by an earlier session
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  startDriver(cfg);
  ASSERT_TRUE(waitFor([&] { return sink_.count() >= 2; }, 6.0)) << driver_->status().last_error;
  EXPECT_EQ(emu_->deviceBaud(), 38400u);
  EXPECT_EQ(driver_->status().baud, 38400);
}

TEST_F(DriverEmulatorTest, StreamingAllocatesNothingPerTelegram)
{
  EmulatorOptions opt;
  startEmulator(opt);
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  cfg.port = link_;
  // The callback runs on the driver thread: it records that thread's allocation count.
  constexpr std::size_t kScans = 60;
  std::array<uint64_t, kScans> counts{};
  std::atomic<std::size_t> seen{ 0 };
  driver_.reset(new LmsDriver(cfg,
                              [&](const LmsScan&)
                              {
                                const std::size_t i = seen.load();
                                if (i < kScans)
                                {
                                  counts[i] = sick_lms_driver::test::threadAllocationCount();
                                  seen.store(i + 1);
                                }
                              }));
  driver_->start();
  ASSERT_TRUE(waitFor([&] { return seen.load() >= kScans; }, 8.0)) << driver_->status().last_error;
  // From the fifth scan on (the stream is settled) nothing is allocated between scans.
  EXPECT_EQ(counts[kScans - 1] - counts[4], 0u) << "allocations over " << kScans - 5 << " scans";
  EXPECT_EQ(driver_->status().reconnects, 0u);
}

TEST(LmsDriverStatic, Validation)
{
  LmsDriverConfig c;
  EXPECT_EQ(LmsDriver::validate(c), "");
  c.baud = 57600;
  EXPECT_EQ(LmsDriver::validate(c).rfind("baud:", 0), 0u);
  c = LmsDriverConfig();
  c.angle = 90;
  EXPECT_EQ(LmsDriver::validate(c).rfind("angle:", 0), 0u);
  c = LmsDriverConfig();
  c.resolution = 0.3;
  EXPECT_EQ(LmsDriver::validate(c).rfind("resolution:", 0), 0u);
  c = LmsDriverConfig();
  c.address = 200;
  EXPECT_EQ(LmsDriver::validate(c).rfind("address:", 0), 0u);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
