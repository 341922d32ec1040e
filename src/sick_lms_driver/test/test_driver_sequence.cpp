/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What LmsDriver sends, seen on the line. A tap (a second pty pair) sits between
 * the driver and the emulator, follows the driver's baud rate, logs every request
 * telegram, and can answer a request with a NAK or swallow it. Checks the start-up
 * sequence, that 66h is never sent, that 77h is written only when the units differ,
 * and the NAK / missing-ACK retries with their pauses.
 */
#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/emulator.h"
#include "sick_lms_driver/lms_driver.h"
#include "sick_lms_driver/serial_port.h"
#include "sick_lms_driver/telegram.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

using namespace sick_lms_driver;
using sick_lms_driver::test::waitFor;

namespace
{
using Clock = std::chrono::steady_clock;

struct Request
{
  uint8_t cmd = 0;
  std::vector<uint8_t> data;
  int baud = 0;  // host rate when it was sent
  Clock::time_point time;
};

/// What the tap does with the Nth request carrying a command.
struct Rule
{
  uint8_t cmd = 0;
  int occurrence = 1;    // 1 = the first one
  bool nak = false;      // answer 15h instead of forwarding
  bool swallow = false;  // forward nothing, answer nothing
};

class Tap
{
public:
  Tap(std::string device_link, std::string host_link)
    : device_link_(std::move(device_link)), host_link_(std::move(host_link))
  {
  }
  ~Tap() { stop(); }

  bool start(std::vector<Rule> rules)
  {
    rules_ = std::move(rules);
    {
      std::lock_guard<std::mutex> l(m_);
      log_.clear();
      fault_times_.clear();
    }
    // Non-blocking master: what the host does not read is lost, not queued forever.
    if (!pty_.open())
      return false;
    ::unlink(host_link_.c_str());
    if (::symlink(pty_.slavePath().c_str(), host_link_.c_str()) != 0)
      return false;
    device_.open(device_link_, 9600);
    run_ = true;
    thread_ = std::thread([this] { loop(); });
    return true;
  }

  void stop()
  {
    run_ = false;
    if (thread_.joinable())
      thread_.join();
    device_.close();
    pty_.closeMaster();
    ::unlink(host_link_.c_str());
  }

  std::vector<Request> requests()
  {
    std::lock_guard<std::mutex> l(m_);
    return log_;
  }

  /// Cuts the line (both directions) while @p on: like a broken RS-422 cable, no EIO.
  void mute(bool on) { muted_ = on; }

  /// Times the tap answered with a NAK or swallowed a request.
  std::vector<Clock::time_point> faultTimes()
  {
    std::lock_guard<std::mutex> l(m_);
    return fault_times_;
  }

private:
  void loop()
  {
    TelegramDecoder dec(DecoderRole::kDevice, 0);
    std::vector<uint8_t> buf(4096);
    while (run_)
    {
      syncBaud();
      pollfd p[2] = { { pty_.master(), POLLIN, 0 }, { device_.fd(), POLLIN, 0 } };
      if (poll(p, 2, 5) <= 0)
        continue;
      if (p[0].revents & POLLIN)
      {
        ssize_t n = ::read(pty_.master(), buf.data(), buf.size());
        // The host may have changed rate just before writing these bytes.
        syncBaud();
        if (n > 0 && !muted_)
          dec.feedAll(buf.data(), static_cast<std::size_t>(n),
                      [this](DecodeEvent ev, const TelegramView& t)
                      {
                        if (ev == DecodeEvent::kTelegram)
                          onRequest(t);
                      });
      }
      if (p[1].revents & POLLIN)
      {
        std::size_t n = 0;
        if (device_.read(buf.data(), buf.size(), 0.0, &n) == IoStatus::kOk && n > 0 && !muted_)
          (void)!::write(pty_.master(), buf.data(), n);
      }
    }
  }

  /// Applies the host's rate, read back from the shared termios, to the device side.
  void syncBaud()
  {
    termios tio{};
    if (tcgetattr(pty_.master(), &tio) == 0)
    {
      int b = baudOfSpeedCode(cfgetospeed(&tio));
      if (b != 0 && b != device_.baud())
        device_.setBaud(b);
    }
  }

  void onRequest(const TelegramView& t)
  {
    Request r;
    r.cmd = t.command();
    r.data.assign(t.data(), t.data() + t.dataSize());
    r.baud = device_.baud();
    r.time = Clock::now();
    int seen = 0;
    {
      std::lock_guard<std::mutex> l(m_);
      log_.push_back(r);
      for (const auto& q : log_)
        seen += q.cmd == r.cmd ? 1 : 0;
    }
    for (const Rule& rule : rules_)
    {
      if (rule.cmd != r.cmd || rule.occurrence != seen)
        continue;
      std::lock_guard<std::mutex> l(m_);
      fault_times_.push_back(Clock::now());
      if (rule.nak)
      {
        uint8_t nak = kNak;
        (void)!::write(pty_.master(), &nak, 1);
      }
      return;
    }
    device_.write(t.bytes(), t.size(), 0.5);
  }

  std::string device_link_, host_link_;
  std::vector<Rule> rules_;
  test::PtyPair pty_;
  SerialPort device_;
  std::atomic<bool> run_{ false };
  std::atomic<bool> muted_{ false };
  std::thread thread_;
  std::mutex m_;
  std::vector<Request> log_;
  std::vector<Clock::time_point> fault_times_;
};

class SequenceTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    EmulatorOptions opt;
    opt.link = device_link_;
    emu_.reset(new Lms2xxEmulator(opt));
    std::string err;
    ASSERT_TRUE(emu_->start(&err)) << err;
  }
  void TearDown() override
  {
    if (driver_)
      driver_->stop();
    tap_.stop();
    emu_->stop();
  }
  /// Runs a driver until it streamed a few scans, then stops it.
  void runDriver(LmsDriverConfig cfg, std::vector<Rule> rules = {})
  {
    ASSERT_TRUE(tap_.start(rules));
    cfg.port = host_link_;
    scans_ = 0;
    driver_.reset(new LmsDriver(cfg, [this](const LmsScan&) { ++scans_; }));
    driver_->start();
    waitFor([this] { return scans_ >= 3; }, 8.0, 0.01);
    status_ = driver_->status();
    driver_->stop();
    // The final 20h 25h crosses the tap after stop() returned.
    waitFor(
        [this]
        {
          const std::vector<Request> r = tap_.requests();
          return !r.empty() && r.back().cmd == kCmdSwitchMode &&
                 r.back().data == std::vector<uint8_t>{ kModeOnRequest };
        },
        1.0);
    requests_ = tap_.requests();
    tap_.stop();
    ASSERT_GE(scans_.load(), 3) << status_.last_error;
  }
  /// The requests as "CMD[/SUB]@baud", e.g. "20/25@9600".
  std::vector<std::string> summary() const
  {
    std::vector<std::string> out;
    for (const auto& r : requests_)
    {
      char s[32];
      if (r.cmd == kCmdSwitchMode && !r.data.empty())
        std::snprintf(s, sizeof(s), "%02X/%02X@%d", r.cmd, r.data[0], r.baud);
      else
        std::snprintf(s, sizeof(s), "%02X@%d", r.cmd, r.baud);
      out.push_back(s);
    }
    return out;
  }
  std::string joined() const
  {
    std::string s;
    for (const auto& x : summary())
      s += x + " ";
    return s;
  }
  int count(uint8_t cmd) const
  {
    int n = 0;
    for (const auto& r : requests_)
      n += r.cmd == cmd ? 1 : 0;
    return n;
  }

  std::string device_link_ = test::uniquePath("seq_dev");
  std::string host_link_ = test::uniquePath("seq_host");
  std::unique_ptr<Lms2xxEmulator> emu_;
  Tap tap_{ device_link_, host_link_ };
  std::unique_ptr<LmsDriver> driver_;
  std::atomic<int> scans_{ 0 };
  LmsDriverStatus status_;
  std::vector<Request> requests_;
};

TEST_F(SequenceTest, StartUpSequenceFromAFreshUnit)
{
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  runDriver(cfg);
  // Desired rate first (no answer from a unit at 9600), then 9600, where it answers;
  // the switch goes out at 9600, everything after at 38400. The unit's default variant
  // is 180/0.5, so 3Bh is needed; its units are already cm, so no 77h.
  const std::vector<std::string> expected{ "20/25@38400", "31@38400",   "31@38400",    "20/25@9600",
                                           "31@9600",     "20/40@9600", "31@38400",    "3A@38400",
                                           "3B@38400",    "74@38400",   "20/24@38400", "20/25@38400" };
  EXPECT_EQ(summary(), expected) << joined();
  EXPECT_EQ(count(kCmdPermanentBaud), 0);
  EXPECT_EQ(count(kCmdWriteConfig), 0);
  for (const auto& r : requests_)
    if (r.cmd == kCmdVariant)
    {
      EXPECT_EQ(r.data, (std::vector<uint8_t>{ 0xB4, 0x00, 0x64, 0x00 }));  // 180 deg, 100/100 deg
    }
  EXPECT_EQ(status_.naks, 0u);
}

TEST_F(SequenceTest, UnitsAreWrittenOnlyWhenTheyDiffer)
{
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  cfg.units = Units::kMm;
  runDriver(cfg);
  // 74h read, installation mode with the password, 77h with units = mm, back to 25h.
  std::size_t i74 = requests_.size();
  for (std::size_t i = 0; i < requests_.size(); ++i)
    if (requests_[i].cmd == kCmdReadConfig)
    {
      i74 = i;
      break;
    }
  ASSERT_LT(i74 + 4, requests_.size()) << joined();
  const std::vector<uint8_t> install{ 0x00, 'S', 'I', 'C', 'K', '_', 'L', 'M', 'S' };
  EXPECT_EQ(requests_[i74 + 1].cmd, kCmdSwitchMode);
  EXPECT_EQ(requests_[i74 + 1].data, install);
  ASSERT_EQ(requests_[i74 + 2].cmd, kCmdWriteConfig) << joined();
  ASSERT_EQ(requests_[i74 + 2].data.size(), kConfigSize);
  EXPECT_EQ(requests_[i74 + 2].data[6], 1) << "units byte (block E) must say mm";
  EXPECT_EQ(requests_[i74 + 3].cmd, kCmdSwitchMode);
  EXPECT_EQ(requests_[i74 + 3].data, std::vector<uint8_t>{ kModeOnRequest });
  EXPECT_EQ(requests_[i74 + 4].data, std::vector<uint8_t>{ kModeContinuous });
  EXPECT_EQ(count(kCmdWriteConfig), 1);
  EXPECT_EQ(count(kCmdPermanentBaud), 0);
  EXPECT_EQ(status_.units, Units::kMm);

  // The unit keeps its configuration: the next start reads mm and writes nothing.
  driver_.reset();
  runDriver(cfg);
  EXPECT_EQ(count(kCmdReadConfig), 1) << joined();
  EXPECT_EQ(count(kCmdWriteConfig), 0) << joined();
  EXPECT_EQ(count(kCmdSwitchMode) > 0, true);
  for (const auto& r : requests_)
    if (r.cmd == kCmdSwitchMode)
      EXPECT_NE(r.data[0], kModeInstallation) << "installation mode entered without a write";
}

TEST_F(SequenceTest, NakIsRetriedAfterAtLeast30ms)
{
  LmsDriverConfig cfg;
  cfg.baud = 38400;
  runDriver(cfg, { Rule{ kCmdType, 1, true, false } });
  ASSERT_EQ(count(kCmdType), 2) << joined();
  std::vector<Clock::time_point> nak = tap_.faultTimes();
  ASSERT_EQ(nak.size(), 1u);
  Clock::time_point retry;
  int seen = 0;
  for (const auto& r : requests_)
    if (r.cmd == kCmdType && ++seen == 2)
      retry = r.time;
  const double gap = std::chrono::duration<double>(retry - nak[0]).count();
  EXPECT_GE(gap, 0.030) << "retransmitted " << gap * 1000 << " ms after the NAK";
  EXPECT_LT(gap, 0.6);
  EXPECT_EQ(status_.naks, 1u);
  EXPECT_EQ(count(kCmdPermanentBaud), 0);
}

TEST_F(SequenceTest, MissingAckIsRetriedAfterTheAckWindow)
{
  LmsDriverConfig cfg;
  cfg.baud = 500000;
  runDriver(cfg, { Rule{ kCmdReadConfig, 1, false, true } });
  ASSERT_EQ(count(kCmdReadConfig), 2) << joined();
  std::vector<Clock::time_point> lost = tap_.faultTimes();
  ASSERT_EQ(lost.size(), 1u);
  Clock::time_point retry;
  int seen = 0;
  for (const auto& r : requests_)
    if (r.cmd == kCmdReadConfig && ++seen == 2)
      retry = r.time;
  const double gap = std::chrono::duration<double>(retry - lost[0]).count();
  // ACK window 100 ms (60 ms plus margin) and the 40 ms pause before the retry.
  EXPECT_GE(gap, 0.1);
  EXPECT_LT(gap, 0.8);
  EXPECT_EQ(status_.timeouts, 1u);
}

TEST_F(SequenceTest, SilentLineIsDetectedAndRecovered)
{
  ASSERT_TRUE(tap_.start({}));
  LmsDriverConfig cfg;
  cfg.port = host_link_;
  cfg.baud = 500000;
  driver_.reset(new LmsDriver(cfg, [this](const LmsScan&) { ++scans_; }));
  driver_->start();
  ASSERT_TRUE(waitFor([this] { return scans_ >= 3; }, 5.0)) << driver_->status().last_error;
  tap_.mute(true);
  const auto muted = Clock::now();
  ASSERT_TRUE(waitFor([this] { return driver_->status().state != DriverState::kStreaming; }, 3.0))
      << "a silent line went unnoticed";
  const double noticed = std::chrono::duration<double>(Clock::now() - muted).count();
  // Two stall periods of max(0.5 s, 5 scan periods) plus one restart attempt.
  EXPECT_LT(noticed, 2.5);
  EXPECT_GE(noticed, 0.9);
  std::this_thread::sleep_until(muted + std::chrono::milliseconds(2000));
  const int before = scans_;
  tap_.mute(false);
  const auto restored = Clock::now();
  const bool resumed = waitFor([&] { return scans_ > before; }, 4.0);
  if (!resumed)
  {
    requests_ = tap_.requests();
    FAIL() << "no scans after the line came back: " << toString(driver_->status().state) << ", "
           << driver_->status().last_error << "; requests: " << joined();
  }
  const double back = std::chrono::duration<double>(Clock::now() - restored).count();
  EXPECT_LT(back, 2.0);
  LmsDriverStatus st = driver_->status();
  EXPECT_EQ(st.reconnects, 1u);
  EXPECT_GE(st.connection_losses, 1u);
  EXPECT_GE(st.timeouts, 2u);
  std::printf("[ silence  ] stall noticed after %.3f s; scans again %.3f s after the line came back\n", noticed, back);
}

TEST_F(SequenceTest, FindsAUnitStillStreamingAtAnotherRate)
{
  ASSERT_TRUE(tap_.start({}));
  LmsDriverConfig cfg;
  cfg.port = host_link_;
  cfg.baud = 500000;
  driver_.reset(new LmsDriver(cfg, [this](const LmsScan&) { ++scans_; }));
  driver_->start();
  ASSERT_TRUE(waitFor([this] { return scans_ >= 3; }, 5.0)) << driver_->status().last_error;
  // A host that died without stopping the stream: the unit keeps sending at 500 kBd.
  tap_.mute(true);
  driver_->stop();
  tap_.mute(false);
  const uint64_t sent = emu_->stats().scans_sent;
  ASSERT_TRUE(waitFor([&] { return emu_->stats().scans_sent > sent + 3; }, 2.0)) << "the unit stopped streaming";
  ASSERT_EQ(emu_->deviceBaud(), 500000u);

  // The next host wants 38400: its probes at 38400, 9600 and 19200 drown in noise.
  cfg.baud = 38400;
  scans_ = 0;
  const auto t0 = Clock::now();
  driver_.reset(new LmsDriver(cfg, [this](const LmsScan&) { ++scans_; }));
  driver_->start();
  ASSERT_TRUE(waitFor([this] { return scans_ >= 1; }, 6.0)) << driver_->status().last_error;
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(took, 3.0);
  EXPECT_EQ(emu_->deviceBaud(), 38400u);
  EXPECT_EQ(driver_->status().baud, 38400);
  std::printf("[ detect   ] unit streaming at 500000 Bd found and switched to 38400 Bd in %.3f s\n", took);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
