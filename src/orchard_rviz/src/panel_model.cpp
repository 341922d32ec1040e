// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
#include "orchard_rviz/panel_model.h"

#include <cmath>
#include <cstdio>

namespace orchard_rviz
{
std::string fixed(double v, int decimals)
{
  if (std::isnan(v))
  {
    return "-";
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

bool controllerAlive(bool received, double since_last_s, double timeout_s)
{
  return received && since_last_s >= 0.0 && since_last_s <= timeout_s;
}

ButtonEnablement buttonsFor(const ControllerView& c, bool alive)
{
  ButtonEnablement b;
  b.stop = true;
  if (!alive)
  {
    return b;
  }
  // a pause shows as reason hold (row_controller's table); a mission's hold
  // is resumed by the mission, but ~resume answers "nothing to resume" then
  // without harm
  const bool paused = c.reason == "hold";
  b.arm = !c.armed;
  b.pause = c.armed && !paused;
  b.resume = c.armed && (!c.latched.empty() || paused);
  b.speed = true;
  return b;
}

std::string stateText(const ControllerView& c, bool alive)
{
  if (!c.received)
  {
    return "no controller (row_controller/state)";
  }
  std::string s = c.state + (c.mode.empty() ? "" : " (" + c.mode + ")") + ", " + armedText(c);
  return alive ? s : s + ", no state for " + fixed(kControllerTimeout, 0) + " s";
}

std::string reasonText(const ControllerView& c)
{
  if (!c.received)
  {
    return "-";
  }
  if (c.reason.empty())
  {
    return "none";
  }
  return c.detail.empty() ? c.reason : c.reason + ": " + c.detail;
}

std::string latchedText(const ControllerView& c)
{
  if (!c.received)
  {
    return "-";
  }
  return c.latched.empty() ? "none" : c.latched + " (Resume clears it)";
}

std::string armedText(const ControllerView& c)
{
  if (!c.received)
  {
    return "-";
  }
  return c.armed ? "armed" : "not armed";
}

std::string speedText(const ControllerView& c)
{
  if (!c.received)
  {
    return "-";
  }
  return fixed(c.speed, 2) + " m/s (set " + fixed(c.speed_setpoint, 2) + " m/s)";
}

std::string ageText(const ControllerView& c)
{
  if (!c.received)
  {
    return "-";
  }
  return std::isnan(c.estimate_age) ? "none yet" : fixed(c.estimate_age, 2) + " s";
}

std::string confidenceText(const EstimateView& e)
{
  if (!e.received)
  {
    return "-";
  }
  return e.valid ? fixed(e.confidence, 2) : fixed(e.confidence, 2) + " (lane not found)";
}

std::string estimateText(const ControllerView& c, const EstimateView& e)
{
  std::string age = ageText(c);
  if (c.received && !std::isnan(c.estimate_age))
  {
    age += " old";
  }
  return age + ", confidence " + confidenceText(e);
}

std::string laneText(const LaneView& l)
{
  if (!l.received)
  {
    return "no mission";
  }
  std::string lane = l.lane >= 0 ? std::to_string(l.lane) : "-";
  return l.phase.empty() ? lane : lane + " (" + l.phase + ")";
}

std::string speedError(double speed, double min_speed, double max_speed)
{
  if (!std::isfinite(speed))
  {
    return "speed must be a number";
  }
  if (speed < min_speed)
  {
    return "speed " + fixed(speed, 2) + " m/s below " + fixed(min_speed, 2) + " m/s";
  }
  if (!std::isnan(max_speed) && speed > max_speed)
  {
    return "speed " + fixed(speed, 2) + " m/s above max_speed " + fixed(max_speed, 2) + " m/s";
  }
  return "";
}

std::string callText(const std::string& name, bool reached, bool success, const std::string& message)
{
  if (!reached)
  {
    return name + " failed: " + message;
  }
  return success ? name + ": " + message : name + " refused: " + message;
}

}  // namespace orchard_rviz
