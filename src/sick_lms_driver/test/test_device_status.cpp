// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
//
// The ROS-free decisions behind the driver's status and rate: the health a status
// byte reports, and BaudFallback's choice of rate after failed switches.
#include <gtest/gtest.h>

#include "sick_lms_driver/connect_sequence.h"
#include "sick_lms_driver/replies.h"

using namespace sick_lms_driver;

TEST(StatusHealth, HealthyUnitsAreOk)
{
  // Standard unit, LMS Fast, RESTART input high, an info level: all healthy.
  for (uint8_t s : { 0x10, 0x18, 0x30, 0x11 })
  {
    EXPECT_EQ(statusHealth(s), DeviceHealth::kOk) << int(s);
    EXPECT_EQ(statusSummary(s), "ok") << int(s);
  }
}

TEST(StatusHealth, PollutionIsAWarningImplausibleValuesAnError)
{
  EXPECT_EQ(statusHealth(0x90), DeviceHealth::kWarn);
  EXPECT_EQ(statusSummary(0x90), "front window polluted");
  EXPECT_EQ(statusHealth(0x50), DeviceHealth::kError);
  EXPECT_EQ(statusSummary(0x50), "implausible measured values");
  // Both: the error wins and both are named, the worst first.
  EXPECT_EQ(statusHealth(0xD0), DeviceHealth::kError);
  EXPECT_EQ(statusSummary(0xD0), "implausible measured values; front window polluted");
}

TEST(StatusHealth, ErrorLevelsFromBits0To2)
{
  EXPECT_EQ(statusHealth(0x12), DeviceHealth::kWarn);
  EXPECT_EQ(statusSummary(0x12), "device warning");
  EXPECT_EQ(statusHealth(0x13), DeviceHealth::kError);
  EXPECT_EQ(statusSummary(0x13), "device reports error level 3");
  EXPECT_EQ(statusHealth(0x14), DeviceHealth::kError);
  // The gearbox mask 0x30 is no fault: bits 4-5 are data source and RESTART.
  EXPECT_EQ(statusHealth(0x30), DeviceHealth::kOk);
}

TEST(BaudFallback, KeepsTheDesiredRateUntilAttemptsFailInARow)
{
  BaudFallback f(500000, 3);
  EXPECT_EQ(f.target(), 500000);
  EXPECT_FALSE(f.switchFailed());
  EXPECT_FALSE(f.switchFailed());
  // A switch that works restarts the count.
  f.switchOk();
  EXPECT_FALSE(f.switchFailed());
  EXPECT_FALSE(f.switchFailed());
  EXPECT_EQ(f.target(), 500000);
  EXPECT_FALSE(f.fellBack());
  EXPECT_TRUE(f.switchFailed());
  EXPECT_EQ(f.target(), 38400);
  EXPECT_TRUE(f.fellBack());
  EXPECT_EQ(f.desired(), 500000);
  EXPECT_EQ(f.failures(), 5);
}

TEST(BaudFallback, StepsDownOneRateAtATimeAndStopsAt9600)
{
  BaudFallback f(500000, 1);
  EXPECT_TRUE(f.switchFailed());
  EXPECT_EQ(f.target(), 38400);
  EXPECT_TRUE(f.switchFailed());
  EXPECT_EQ(f.target(), 19200);
  EXPECT_TRUE(f.switchFailed());
  EXPECT_EQ(f.target(), 9600);
  EXPECT_FALSE(f.switchFailed());
  EXPECT_EQ(f.target(), 9600);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
