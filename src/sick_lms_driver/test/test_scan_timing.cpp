/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The LMS scan timing and the termios speed codes of the protocol library: the one
 * place the driver, the serial port and the emulator take them from.
 */
#include "sick_lms_driver/line_speed.h"
#include "sick_lms_driver/scan_timing.h"

#include <gtest/gtest.h>

using namespace sick_lms_driver;

namespace
{
TEST(ScanTiming, RotationsValuesAndInterlacing)
{
  EXPECT_DOUBLE_EQ(kRotationPeriod, 0.01332);
  EXPECT_EQ(rotationsPerScan(1.0), 1);
  EXPECT_EQ(rotationsPerScan(0.5), 2);
  EXPECT_EQ(rotationsPerScan(0.25), 4);
  EXPECT_EQ(valuesPerScan(180, 1.0), 181);
  EXPECT_EQ(valuesPerScan(180, 0.5), 361);
  EXPECT_EQ(valuesPerScan(100, 0.25), 401);
  EXPECT_TRUE(usesInterlaced(180, 0.25));
  EXPECT_FALSE(usesInterlaced(180, 0.5));
  EXPECT_FALSE(usesInterlaced(100, 0.5));
  EXPECT_FALSE(usesInterlaced(100, 0.25));
  EXPECT_TRUE(sameResolution(0.25, 0.2500000001));
  EXPECT_FALSE(sameResolution(0.25, 0.26));
}

TEST(ScanTiming, FrameBytesAndScanTimes)
{
  EXPECT_EQ(scanFrameBytes(181), 372u);
  EXPECT_EQ(frameBytes(180, 1.0), 372);
  EXPECT_EQ(frameBytes(180, 0.5), 732);
  EXPECT_EQ(frameBytes(180, 0.25), 372);  // one 181-value rotation per telegram
  EXPECT_EQ(frameBytes(100, 0.25), 812);
  EXPECT_NEAR(scanTime(2), 0.02664, 1e-12);
  EXPECT_NEAR(beamTime(), 0.01332 / 360.0, 1e-15);
}

TEST(ScanTiming, RatesNativeAndLineBound)
{
  EXPECT_NEAR(nativeRate(1.0), 75.08, 0.01);
  EXPECT_NEAR(expectedRate(180, 1.0, 38400), 10.32, 0.01);
  EXPECT_NEAR(expectedRate(180, 1.0, 500000), 75.08, 0.01);
  EXPECT_NEAR(expectedRate(180, 1.0, 9600), 2.58, 0.01);
  EXPECT_NEAR(expectedRate(100, 0.25, 500000), 18.77, 0.01);
  EXPECT_NEAR(expectedRate(180, 0.5, 500000), 37.54, 0.01);
  EXPECT_NEAR(expectedRate(180, 0.5, 38400), 5.25, 0.01);
  EXPECT_NEAR(expectedRate(180, 0.25, 500000), 18.77, 0.01);
  EXPECT_NEAR(linkRate(180, 0.25, 38400), 38400.0 / 3720.0 / 4.0, 1e-9);
  EXPECT_NEAR(1.0 / streamPeriod(181, 1, 38400), 10.32, 0.05);
  EXPECT_NEAR(1.0 / streamPeriod(181, 1, 500000), 75.08, 0.1);
  EXPECT_NEAR(1.0 / streamPeriod(361, 2, 500000), 37.54, 0.1);
}

TEST(LineSpeed, SpeedCodesRoundTripForLmsRatesOnly)
{
  for (int baud : kLmsBauds)
  {
    EXPECT_TRUE(isLmsBaud(baud));
    EXPECT_NE(speedCodeOfBaud(baud), 0u);
    EXPECT_EQ(baudOfSpeedCode(speedCodeOfBaud(baud)), baud);
  }
  EXPECT_EQ(speedCodeOfBaud(500000), static_cast<speed_t>(B500000));
  EXPECT_FALSE(isLmsBaud(57600));
  EXPECT_EQ(speedCodeOfBaud(115200), 0u);
  EXPECT_EQ(baudOfSpeedCode(B115200), 0);
  EXPECT_DOUBLE_EQ(byteTime(38400), 10.0 / 38400.0);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
