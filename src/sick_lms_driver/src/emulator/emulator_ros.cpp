/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// ROS side of lms2xx_emulator: params, sim/scan as range source, ~unplug,
// the device's counters on /diagnostics.
#include "emulator_ros.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64.h>
#include <std_msgs/UInt8.h>

#include <cmath>
#include <limits>
#include <mutex>

namespace sick_lms_driver
{
namespace
{
// Longest wait of the device loop on simulated time [wall s]: /clock steps every few
// ms of wall time, and the loop must see each step.
constexpr double kSimClockPoll = 0.001;

/// Ranges from the newest sensor_msgs/LaserScan, sampled at the nearest ray;
/// the built-in scene until the first message arrives (so the node also
/// works where nothing publishes sim/scan).
class LaserScanSource : public RangeSource
{
public:
  void update(const sensor_msgs::LaserScan::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    scan_ = msg;
  }

  void fill(double angle_min, double increment, std::size_t n, float* ranges) override
  {
    sensor_msgs::LaserScan::ConstPtr scan;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      scan = scan_;
    }
    if (!scan)
      return scene_.fill(angle_min, increment, n, ranges);
    for (std::size_t i = 0; i < n; ++i)
    {
      ranges[i] = std::numeric_limits<float>::infinity();
      if (scan->ranges.empty() || scan->angle_increment == 0.0f)
        continue;
      const double a = angle_min + static_cast<double>(i) * increment;
      const long j = std::lround((a - scan->angle_min) / scan->angle_increment);
      if (j < 0 || j >= static_cast<long>(scan->ranges.size()))
        continue;
      const float r = scan->ranges[static_cast<std::size_t>(j)];
      ranges[i] = (std::isfinite(r) && r > scan->range_max) ? std::numeric_limits<float>::infinity() : r;
    }
  }

private:
  std::mutex mutex_;
  sensor_msgs::LaserScan::ConstPtr scan_;
  OrchardScene scene_;
};

/// The emulator's counters as one diagnostic status: a soak or a test compares the
/// scans the device sent with the scans the driver published.
void emulatorStatus(const Lms2xxEmulator& emulator, diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  const EmulatorStats s = emulator.stats();
  const std::string slave = emulator.slaveName();
  if (slave.empty())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "unplugged");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "linked");
  stat.add("Device baud", emulator.deviceBaud());
  stat.add("Requests", s.requests);
  stat.add("Scans sent", s.scans_sent);
  stat.add("Scans corrupted", s.scans_corrupted);
  stat.add("NAKs", s.naks);
  stat.add("Incorrect commands", s.incorrect);
  stat.add("Bytes dropped", s.bytes_dropped);
  stat.add("Garbage bursts", s.garbage_bursts);
  stat.add("Unplugs", s.unplugs);
  stat.add("Mismatched bytes", s.mismatched_bytes);
  stat.add("Baud switches", s.baud_switches);
}

}  // namespace

int runRosEmulator(int argc, char** argv, EmulatorOptions options)
{
  ros::init(argc, argv, "lms2xx_emulator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  // ~wall_clock: stay on the steady clock on sim time (a real unit's line against a
  // simulated ROS clock, as the driver's sim-clock test wants it).
  bool wall_clock = false;
  const std::string problem = readEmulatorParams(pnh, &options, &wall_clock);
  if (!problem.empty())
  {
    ROS_FATAL("lms2xx_emulator: %s", problem.c_str());
    return 2;
  }
  Lms2xxEmulator emulator(options);
  auto source = std::make_shared<LaserScanSource>();
  emulator.setRangeSource(source);
  const bool sim_time = ros::Time::isSimTime() && !wall_clock;
  if (sim_time)
  {
    // On simulated time the device lives on it: its rotations (75 Hz), the byte time of
    // its line and its reset are simulated seconds, so a faster or slower simulation
    // sees the same scanner. Its timeline starts at the first /clock.
    if (!ros::Time::waitForValid())
      return 0;
    emulator.setClock([] { return ros::Time::now().toSec(); }, kSimClockPoll);
  }
  std::string error;
  if (!emulator.start(&error))
  {
    ROS_FATAL("lms2xx_emulator: %s", error.c_str());
    return 1;
  }
  ros::Subscriber scan_sub = nh.subscribe<sensor_msgs::LaserScan>(
      "sim/scan", 1, [source](const sensor_msgs::LaserScan::ConstPtr& m) { source->update(m); });
  ros::Subscriber unplug_sub = pnh.subscribe<std_msgs::Float64>(
      "unplug", 1, [&emulator](const std_msgs::Float64::ConstPtr& m) { emulator.unplug(m->data); });
  ros::Subscriber flags_sub = pnh.subscribe<std_msgs::UInt8>(
      "status_flags", 1,
      [&emulator](const std_msgs::UInt8::ConstPtr& m)
      {
        if ((m->data & ~kStatusFlagsMask) != 0)
          ROS_WARN("lms2xx_emulator: ~status_flags 0x%02X: bits outside 0xC7 ignored", m->data);
        emulator.setStatusFlags(m->data);
        ROS_INFO("lms2xx_emulator: status flags 0x%02X", m->data & kStatusFlagsMask);
      });
  diagnostic_updater::Updater updater;
  updater.setHardwareID("LMS 2xx emulator on " + options.link);
  updater.add("LMS 2xx emulator",
              [&emulator](diagnostic_updater::DiagnosticStatusWrapper& stat) { emulatorStatus(emulator, stat); });
  // Updater::update() publishes once per ~diagnostic_period (1 s); polled more often so
  // the counters are at most that old.
  ros::Timer diag_timer = nh.createTimer(ros::Duration(0.1), [&updater](const ros::TimerEvent&) { updater.update(); });
  ROS_INFO("lms2xx_emulator: %s -> %s at %u Bd, on %s time (rotations from %.6f s)", options.link.c_str(),
           emulator.slaveName().c_str(), options.baud, sim_time ? "simulated" : "wall", emulator.timelineStart());
  ros::spin();
  emulator.stop();
  return 0;
}

}  // namespace sick_lms_driver
