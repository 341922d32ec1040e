// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
//
// The operator panel's logic: texts and button enablement for the
// controller's states (orchard_control's stop table).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orchard_rviz/panel_model.h"

using namespace orchard_rviz;

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();

ControllerView state(const std::string& s, const std::string& reason, const std::string& latched, bool armed)
{
  ControllerView c;
  c.received = true;
  c.state = s;
  c.mode = "row";
  c.reason = reason;
  c.latched = latched;
  c.armed = armed;
  c.speed = 0.0;
  c.speed_setpoint = 0.36;
  c.estimate_age = 0.05;
  return c;
}
}  // namespace

TEST(Alive, NeedsARecentState)
{
  EXPECT_FALSE(controllerAlive(false, 0.0));
  EXPECT_TRUE(controllerAlive(true, 0.0));
  EXPECT_TRUE(controllerAlive(true, kControllerTimeout));
  EXPECT_FALSE(controllerAlive(true, kControllerTimeout + 0.01));
  EXPECT_FALSE(controllerAlive(true, -1.0));  // a clock that went back is no proof of life
  EXPECT_TRUE(controllerAlive(true, 4.0, 5.0));
}

TEST(Buttons, NothingButStopWithoutAController)
{
  ControllerView none;
  ButtonEnablement b = buttonsFor(none, false);
  EXPECT_FALSE(b.arm);
  EXPECT_FALSE(b.pause);
  EXPECT_FALSE(b.resume);
  EXPECT_FALSE(b.speed);
  EXPECT_TRUE(b.stop);
  // a controller gone silent while armed: still only Stop
  b = buttonsFor(state("running", "", "", true), false);
  EXPECT_FALSE(b.arm || b.pause || b.resume || b.speed);
  EXPECT_TRUE(b.stop);
}

TEST(Buttons, ArmWhileNotArmed)
{
  ButtonEnablement b = buttonsFor(state("waiting", "not_armed", "", false), true);
  EXPECT_TRUE(b.arm);
  EXPECT_FALSE(b.pause);
  EXPECT_FALSE(b.resume);
  EXPECT_TRUE(b.stop);
  EXPECT_TRUE(b.speed);
}

TEST(Buttons, PauseWhileRunning)
{
  ButtonEnablement b = buttonsFor(state("running", "", "", true), true);
  EXPECT_FALSE(b.arm);
  EXPECT_TRUE(b.pause);
  EXPECT_FALSE(b.resume);
  EXPECT_TRUE(b.stop);
}

TEST(Buttons, ResumeWhilePaused)
{
  ButtonEnablement b = buttonsFor(state("stopping", "hold", "", true), true);
  EXPECT_FALSE(b.arm);
  EXPECT_FALSE(b.pause);
  EXPECT_TRUE(b.resume);
}

TEST(Buttons, ResumeWhileLatched)
{
  for (const char* latch : { "e_stop", "obstacle", "row_end", "stale", "gap", "lane_not_found" })
  {
    ButtonEnablement b = buttonsFor(state("stopped", latch, latch, true), true);
    EXPECT_TRUE(b.resume) << latch;
    EXPECT_TRUE(b.pause) << latch;
    EXPECT_FALSE(b.arm) << latch;
  }
  // latched but disarmed (~stop after a latch): arm first, resume refused by the controller
  ButtonEnablement b = buttonsFor(state("waiting", "not_armed", "obstacle", false), true);
  EXPECT_TRUE(b.arm);
  EXPECT_FALSE(b.resume);
}

TEST(Text, State)
{
  ControllerView none;
  EXPECT_EQ(stateText(none, false), "no controller (row_controller/state)");
  ControllerView c = state("running", "", "", true);
  c.mode = "path";
  EXPECT_EQ(stateText(c, true), "running (path), armed");
  EXPECT_EQ(stateText(c, false), "running (path), armed, no state for 3 s");
  EXPECT_EQ(stateText(state("waiting", "not_armed", "", false), true), "waiting (row), not armed");
  EXPECT_EQ(armedText(c), "armed");
  EXPECT_EQ(armedText(state("waiting", "not_armed", "", false)), "not armed");
  EXPECT_EQ(armedText(none), "-");
}

TEST(Text, ReasonAndLatch)
{
  ControllerView c = state("running", "", "", true);
  EXPECT_EQ(reasonText(c), "none");
  EXPECT_EQ(latchedText(c), "none");
  c = state("stopping", "obstacle", "obstacle", true);
  c.detail = "clearance 0.80 m";
  EXPECT_EQ(reasonText(c), "obstacle: clearance 0.80 m");
  EXPECT_EQ(latchedText(c), "obstacle (Resume clears it)");
  c.detail = "";
  EXPECT_EQ(reasonText(c), "obstacle");
  EXPECT_EQ(reasonText(ControllerView()), "-");
  EXPECT_EQ(latchedText(ControllerView()), "-");
}

TEST(Text, SpeedAgeConfidence)
{
  ControllerView c = state("running", "", "", true);
  c.speed = 0.354;
  EXPECT_EQ(speedText(c), "0.35 m/s (set 0.36 m/s)");
  c.speed = -0.5;
  EXPECT_EQ(speedText(c), "-0.50 m/s (set 0.36 m/s)");
  EXPECT_EQ(ageText(c), "0.05 s");
  c.estimate_age = kNaN;
  EXPECT_EQ(ageText(c), "none yet");
  EXPECT_EQ(ageText(ControllerView()), "-");
  EXPECT_EQ(speedText(ControllerView()), "-");

  EstimateView e;
  EXPECT_EQ(confidenceText(e), "-");
  e.received = true;
  e.valid = true;
  e.confidence = 0.816;
  EXPECT_EQ(confidenceText(e), "0.82");
  c.estimate_age = 0.081;
  EXPECT_EQ(estimateText(c, e), "0.08 s old, confidence 0.82");
  e.valid = false;
  e.confidence = 0.0;
  EXPECT_EQ(confidenceText(e), "0.00 (lane not found)");
  c.estimate_age = kNaN;
  EXPECT_EQ(estimateText(c, e), "none yet, confidence 0.00 (lane not found)");
  EXPECT_EQ(estimateText(ControllerView(), EstimateView()), "-, confidence -");
}

TEST(Text, Lane)
{
  LaneView l;
  EXPECT_EQ(laneText(l), "no mission");
  l.received = true;
  l.lane = 3;
  l.phase = "turn";
  EXPECT_EQ(laneText(l), "3 (turn)");
  l.phase = "";
  EXPECT_EQ(laneText(l), "3");
  l.lane = -1;
  l.phase = "idle";
  EXPECT_EQ(laneText(l), "- (idle)");
}

TEST(Speed, Bounds)
{
  EXPECT_EQ(speedError(0.5, 0.0, 1.5), "");
  EXPECT_EQ(speedError(0.0, 0.0, 1.5), "");
  EXPECT_EQ(speedError(1.5, 0.0, 1.5), "");
  EXPECT_EQ(speedError(1.6, 0.0, 1.5), "speed 1.60 m/s above max_speed 1.50 m/s");
  EXPECT_EQ(speedError(-0.1, 0.0, 1.5), "speed -0.10 m/s below 0.00 m/s");
  EXPECT_EQ(speedError(3.0, 0.0, kNaN), "");  // bound not known yet: the controller decides
  EXPECT_EQ(speedError(kNaN, 0.0, 1.5), "speed must be a number");
  EXPECT_EQ(speedError(std::numeric_limits<double>::infinity(), 0.0, kNaN), "speed must be a number");
}

TEST(Text, Calls)
{
  EXPECT_EQ(callText("arm", true, true, "armed"), "arm: armed");
  EXPECT_EQ(callText("pause", true, false, "not armed"), "pause refused: not armed");
  EXPECT_EQ(callText("stop", false, false, "row_controller/stop not available"),
            "stop failed: row_controller/stop not available");
  EXPECT_EQ(fixed(kNaN, 2), "-");
  EXPECT_EQ(fixed(1.005, 1), "1.0");
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
