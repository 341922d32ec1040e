// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
//
// The operator panel's logic without Qt or ROS: what each field shows and
// which buttons may be pressed, from plain copies of the controller's state,
// the filtered estimate and the mission's feedback. The rviz panel only
// copies messages in and texts out.
#pragma once

#include <limits>
#include <string>

namespace orchard_rviz
{
/// The fields of orchard_msgs/ControllerState the panel shows.
struct ControllerView
{
  bool received = false;  ///< a state has arrived since the panel started
  std::string state;      ///< waiting | running | gap | stopping | stopped
  std::string mode;       ///< row | path | hold
  std::string reason;     ///< why the speed is zero now ("" none)
  std::string detail;     ///< one line on the reason
  std::string latched;    ///< the latched stop ("" none)
  bool armed = false;
  double speed = std::numeric_limits<double>::quiet_NaN();           ///< m/s, commanded
  double speed_setpoint = std::numeric_limits<double>::quiet_NaN();  ///< m/s
  double estimate_age = std::numeric_limits<double>::quiet_NaN();    ///< s, NaN: none yet
};

/// The fields of orchard_msgs/RowEstimate (row_estimate_filtered) the panel shows.
struct EstimateView
{
  bool received = false;
  bool valid = false;
  double confidence = std::numeric_limits<double>::quiet_NaN();  ///< 0..1
};

/// The fields of orchard_msgs/DriveBlockFeedback the panel shows.
struct LaneView
{
  bool received = false;  ///< a mission has sent feedback
  std::string phase;      ///< idle | row | turn | acquire | paused | done | failed | cancelled
  int lane = -1;          ///< lane index (between rows lane and lane + 1)
};

/// Which operator buttons may be pressed.
struct ButtonEnablement
{
  bool arm = false;
  bool pause = false;
  bool resume = false;
  bool stop = true;
  bool speed = false;
};

/// Seconds without a ControllerState after which the controller counts as
/// gone: it publishes at 1 Hz at least, so three periods.
constexpr double kControllerTimeout = 3.0;

/// Whether the controller is alive.
/// @param received a state has arrived
/// @param since_last_s s since the newest state arrived (wall clock)
/// @param timeout_s s allowed without a state
bool controllerAlive(bool received, double since_last_s, double timeout_s = kControllerTimeout);

/// The buttons for the controller's state: Arm while not armed, Pause while
/// armed and not paused (reason hold), Resume while armed with a latched stop
/// or paused, the speed while the controller is alive. Stop is always enabled:
/// the operator's stop is never greyed out, even when the controller seems gone.
/// @param c the controller's state
/// @param alive controllerAlive()
ButtonEnablement buttonsFor(const ControllerView& c, bool alive);

/// State, mode and arming in one line: "running (row), armed"; "no
/// controller ..." before any state, and a note when it has gone silent.
std::string stateText(const ControllerView& c, bool alive);

/// The stop reason with its detail: "none" or "obstacle: 1.20 m ahead".
std::string reasonText(const ControllerView& c);

/// The latched stop: "none", or "e_stop (Resume clears it)".
std::string latchedText(const ControllerView& c);

/// "armed" or "not armed".
std::string armedText(const ControllerView& c);

/// The commanded speed and set-point: "0.36 m/s (set 0.36 m/s)".
std::string speedText(const ControllerView& c);

/// The estimate's age in s: "0.08 s", "none yet" (NaN), "-" (no state).
std::string ageText(const ControllerView& c);

/// The filtered estimate's confidence: "0.82", "0.00 (lane not found)", "-".
std::string confidenceText(const EstimateView& e);

/// The estimate in one line: "0.08 s old, confidence 0.82".
std::string estimateText(const ControllerView& c, const EstimateView& e);

/// The mission's lane: "3 (row)", or "no mission" before any feedback.
std::string laneText(const LaneView& l);

/// Checks a requested speed set-point against the controller's bounds.
/// @param speed m/s requested
/// @param min_speed m/s, lower bound (the reconfigure description's min)
/// @param max_speed m/s, upper bound (NaN: not known yet, any finite speed >= min passes)
/// @return "" when it may be sent, else one line saying why not
std::string speedError(double speed, double min_speed, double max_speed);

/// The status line after an operator call: "arm: armed", "pause refused: not
/// armed", "arm failed: row_controller/arm not available".
/// @param name the call (arm, pause, resume, stop, speed)
/// @param reached the service answered
/// @param success its answer's success
/// @param message its answer's message, or why it was not reached
std::string callText(const std::string& name, bool reached, bool success, const std::string& message);

/// Formats a value with a fixed number of decimals ("-" for NaN).
std::string fixed(double v, int decimals);

}  // namespace orchard_rviz
