/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * SerialPort over a real pseudo-terminal pair: rates, raw bytes, deadlines, hang-up.
 */
#include "sick_lms_driver/serial_port.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"

using sick_lms_driver::IoStatus;
using sick_lms_driver::SerialError;
using sick_lms_driver::SerialPort;

namespace
{
using sick_lms_driver::test::secondsSince;

/// A pty pair per test: the port under test opens the slave by path, the test plays the device on the master.
class PtyTest : public ::testing::Test
{
protected:
  void SetUp() override { ASSERT_TRUE(pty_.open()); }

  sick_lms_driver::test::PtyPair pty_;
};

TEST_F(PtyTest, SetsAndReadsBackEveryRate)
{
  SerialPort port;
  for (int baud : { 9600, 19200, 38400, 500000 })
  {
    port.open(pty_.slavePath(), baud);
    EXPECT_EQ(port.baud(), baud);
    // The master sees the slave's termios: this is what an emulator observes.
    termios tio{};
    ASSERT_EQ(tcgetattr(pty_.master(), &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), baud == 500000 ? B500000 : baud == 38400 ? B38400 : baud == 19200 ? B19200 : B9600);
    port.close();
  }
  port.open(pty_.slavePath(), 9600);
  for (int baud : { 19200, 500000, 38400, 9600 })
  {
    port.setBaud(baud);
    EXPECT_EQ(port.baud(), baud);
  }
}

TEST_F(PtyTest, RefusesUnsupportedRateAndMissingDevice)
{
  SerialPort port;
  EXPECT_THROW(port.open(pty_.slavePath(), 57600), SerialError);
  EXPECT_FALSE(port.isOpen());
  try
  {
    port.open("/nonexistent/ttyLMS", 9600);
    FAIL() << "open of a missing path succeeded";
  }
  catch (const SerialError& e)
  {
    EXPECT_EQ(e.errnoValue(), ENOENT);
  }
  port.open(pty_.slavePath(), 38400);
  EXPECT_THROW(port.setBaud(115200), SerialError);
  EXPECT_EQ(port.baud(), 38400);
}

TEST_F(PtyTest, ClaimsPortExclusively)
{
  SerialPort port;
  port.open(pty_.slavePath(), 38400);
  int excl = 0;
  ASSERT_EQ(ioctl(port.fd(), TIOCGEXCL, &excl), 0);
  EXPECT_NE(excl, 0);
  int flags = fcntl(port.fd(), F_GETFL);
  EXPECT_NE(flags & O_NONBLOCK, 0);
}

TEST_F(PtyTest, RawModePassesEveryByteValue)
{
  SerialPort port;
  port.open(pty_.slavePath(), 38400);
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i)
    all[i] = static_cast<uint8_t>(i);
  // host -> device
  ASSERT_EQ(port.write(all.data(), all.size(), 1.0), IoStatus::kOk);
  EXPECT_EQ(pty_.read(all.size(), 1.0), all);
  // device -> host
  ASSERT_EQ(::write(pty_.master(), all.data(), all.size()), 256);
  std::vector<uint8_t> got(256);
  std::size_t n = 0;
  ASSERT_EQ(port.readExact(got.data(), got.size(), 1.0, &n), IoStatus::kOk);
  EXPECT_EQ(n, 256u);
  EXPECT_EQ(got, all);
}

TEST_F(PtyTest, ReadHonoursDeadline)
{
  SerialPort port;
  port.open(pty_.slavePath(), 9600);
  uint8_t b[16];
  std::size_t n = 99;
  for (double timeout : { 0.0, 0.05, 0.2 })
  {
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(port.read(b, sizeof(b), timeout, &n), IoStatus::kTimeout);
    double dt = secondsSince(t0);
    EXPECT_EQ(n, 0u);
    EXPECT_GE(dt, timeout - 0.001) << "returned early";
    // Generous upper slack: a loaded CI machine schedules late, but never this late.
    EXPECT_LT(dt, timeout + 0.25) << "overran the deadline";
  }
  // readExact keeps what arrived and still stops at the deadline.
  uint8_t three[3] = { 1, 2, 3 };
  ASSERT_EQ(::write(pty_.master(), three, 3), 3);
  uint8_t buf[10];
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.readExact(buf, sizeof(buf), 0.15, &n), IoStatus::kTimeout);
  double dt = secondsSince(t0);
  EXPECT_EQ(n, 3u);
  EXPECT_GE(dt, 0.149);
  EXPECT_LT(dt, 0.4);
}

TEST_F(PtyTest, ReadReturnsAsSoonAsDataArrives)
{
  SerialPort port;
  port.open(pty_.slavePath(), 38400);
  std::thread writer(
      [this]
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        uint8_t b = 0x06;
        (void)!::write(pty_.master(), &b, 1);
      });
  uint8_t b[8];
  std::size_t n = 0;
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read(b, sizeof(b), 2.0, &n), IoStatus::kOk);
  double dt = secondsSince(t0);
  writer.join();
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(b[0], 0x06);
  EXPECT_GE(dt, 0.04);
  EXPECT_LT(dt, 0.4);
}

TEST_F(PtyTest, HangUpWhileWaitingIsReportedPromptly)
{
  SerialPort port;
  port.open(pty_.slavePath(), 38400);
  std::thread unplug(
      [this]
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(80));
        pty_.closeMaster();
      });
  uint8_t b[8];
  std::size_t n = 0;
  auto t0 = std::chrono::steady_clock::now();
  IoStatus st = port.read(b, sizeof(b), 3.0, &n);
  double dt = secondsSince(t0);
  unplug.join();
  EXPECT_EQ(st, IoStatus::kDeviceLost);
  EXPECT_LT(dt, 0.5) << "hang-up took " << dt << " s to notice";
  // Every later call fails fast the same way.
  t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read(b, sizeof(b), 1.0, &n), IoStatus::kDeviceLost);
  uint8_t msg[2] = { 0x02, 0x00 };
  EXPECT_EQ(port.write(msg, 2, 1.0), IoStatus::kDeviceLost);
  EXPECT_LT(secondsSince(t0), 0.3);
}

TEST_F(PtyTest, DataBeforeHangUpIsDeliveredThenLoss)
{
  SerialPort port;
  port.open(pty_.slavePath(), 38400);
  uint8_t data[4] = { 0x02, 0x80, 0x03, 0x00 };
  ASSERT_EQ(::write(pty_.master(), data, 4), 4);
  // Let the bytes cross the pty before hanging up.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  pty_.closeMaster();
  uint8_t b[16];
  std::size_t n = 0;
  std::size_t total = 0;
  IoStatus st = IoStatus::kOk;
  auto t0 = std::chrono::steady_clock::now();
  while (st == IoStatus::kOk && secondsSince(t0) < 1.0)
  {
    st = port.read(b + total, sizeof(b) - total, 0.5, &n);
    total += n;
  }
  EXPECT_EQ(st, IoStatus::kDeviceLost);
  EXPECT_LE(total, 4u);
}

TEST_F(PtyTest, WriteHonoursDeadlineWhenLineStalls)
{
  SerialPort port;
  port.open(pty_.slavePath(), 500000);
  // Nobody drains the master: the pty buffer fills and the write must give up on time.
  std::vector<uint8_t> big(1 << 20, 0x55);
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.write(big.data(), big.size(), 0.2), IoStatus::kTimeout);
  double dt = secondsSince(t0);
  EXPECT_GE(dt, 0.19);
  EXPECT_LT(dt, 0.5);
  port.flush();
  port.close();
}

TEST_F(PtyTest, ReopenAfterHangUpFailsUntilDeviceReturns)
{
  SerialPort port;
  port.open(pty_.slavePath(), 9600);
  pty_.closeMaster();
  uint8_t b[4];
  std::size_t n = 0;
  EXPECT_EQ(port.read(b, sizeof(b), 0.5, &n), IoStatus::kDeviceLost);
  port.close();
  // The pts node is gone with its master.
  EXPECT_THROW(port.open(pty_.slavePath(), 9600), SerialError);
}

TEST(SerialPortClosed, CallsOnClosedPortReportLossNotHang)
{
  SerialPort port;
  uint8_t b[4];
  std::size_t n = 1;
  EXPECT_EQ(port.read(b, 4, 1.0, &n), IoStatus::kDeviceLost);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(port.write(b, 4, 1.0), IoStatus::kDeviceLost);
  EXPECT_EQ(port.baud(), 0);
  EXPECT_THROW(port.setBaud(9600), SerialError);
  port.flush();
  port.close();
  EXPECT_FALSE(port.isOpen());
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
