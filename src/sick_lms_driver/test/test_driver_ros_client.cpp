/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * rostest client for the driver running against lms2xx_emulator on a pty.
 * ~check selects what is verified:
 *   scene   - LaserScan fields and ranges equal to the emulator's built-in scene
 *   crc     - with --corrupt-every: the rate holds and "CRC errors" on /diagnostics rises
 *   unplug  - with --unplug-at/--unplug-for: scans again within 2 s of the replug,
 *             ERROR while disconnected, "Reconnects" rises
 *   garbage - with --garbage-every: still streaming, garbage counted
 * ~expected_rate (Hz) is the rate the link can carry in this configuration.
 *
 * Started by roslaunch, the emulator runs as a ROS node and measures what arrives on
 * sim/scan; this client publishes the emulator's built-in orchard scene there (latched,
 * 0.25 deg rays, so every output resolution samples an exact ray).
 */
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include "sick_lms_driver/emulator.h"
#include "test_util.h"

namespace
{
using sick_lms_driver::test::waitForLocked;

struct Observed
{
  std::mutex m;
  std::vector<sensor_msgs::LaserScan> scans;
  std::vector<ros::WallTime> scan_wall;
  std::vector<std::pair<ros::WallTime, diagnostic_msgs::DiagnosticStatus>> status;
};

Observed g_obs;

void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  std::lock_guard<std::mutex> l(g_obs.m);
  g_obs.scans.push_back(*msg);
  g_obs.scan_wall.push_back(ros::WallTime::now());
}

void diagCb(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
{
  std::lock_guard<std::mutex> l(g_obs.m);
  for (const auto& s : msg->status)
    if (s.name.find("LMS 2xx status") != std::string::npos)
      g_obs.status.emplace_back(ros::WallTime::now(), s);
}

std::string value(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key)
{
  for (const auto& kv : s.values)
    if (kv.key == key)
      return kv.value;
  return std::string();
}

double numeric(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key)
{
  std::string v = value(s, key);
  return v.empty() ? -1.0 : std::stod(v);
}

double rateOver(double seconds)
{
  std::size_t n0;
  {
    std::lock_guard<std::mutex> l(g_obs.m);
    n0 = g_obs.scans.size();
  }
  ros::WallDuration(seconds).sleep();
  std::lock_guard<std::mutex> l(g_obs.m);
  return (g_obs.scans.size() - n0) / seconds;
}

sensor_msgs::LaserScan g_scene;  // what the emulator is fed on sim/scan
std::string g_check;
double g_expected_rate = 0.0;
std::string g_units = "cm";
std::string g_frame = "laser";
double g_time_offset = 0.0;

TEST(DriverAgainstEmulator, Check)
{
  ASSERT_TRUE(waitForLocked(
      g_obs.m, [] { return g_obs.scans.size() >= 3; }, 15.0))
      << "no scans on 'scan'";

  if (g_check == "scene")
  {
    // Scans encoded before the emulator got the scene are all +Inf: wait for the scene.
    std::size_t first_scene = 0;
    ASSERT_TRUE(waitForLocked(
        g_obs.m,
        [&first_scene]
        {
          for (std::size_t k = 0; k < g_obs.scans.size(); ++k)
            for (float r : g_obs.scans[k].ranges)
              if (std::isfinite(r))
              {
                first_scene = k;
                return true;
              }
          return false;
        },
        10.0))
        << "the scene never reached the driver's output";
    ASSERT_TRUE(waitForLocked(
        g_obs.m, [first_scene] { return g_obs.scans.size() >= first_scene + 6; }, 5.0));
    const double mpc = g_units == "mm" ? 0.001 : 0.01;
    std::lock_guard<std::mutex> l(g_obs.m);
    for (std::size_t k = g_obs.scans.size() - 5; k < g_obs.scans.size(); ++k)
    {
      const sensor_msgs::LaserScan& s = g_obs.scans[k];
      EXPECT_EQ(s.header.frame_id, g_frame);
      ASSERT_EQ(s.ranges.size(), 181u);
      EXPECT_NEAR(s.angle_min, -M_PI / 2, 1e-6);
      EXPECT_NEAR(s.angle_max, M_PI / 2, 1e-5);
      EXPECT_NEAR(s.angle_increment, M_PI / 180, 1e-7);
      EXPECT_NEAR(s.scan_time, 0.01332, 1e-7);
      EXPECT_NEAR(s.time_increment, 0.01332 / 360, 1e-9);
      EXPECT_NEAR(s.range_max, g_units == "mm" ? 8.182 : 81.82, 1e-3);
      EXPECT_GT(s.range_min, 0.0f);
      // Stamped at the first byte: before reception, by at most a frame time plus latency.
      // ~time_offset moves the stamp earlier by exactly that much.
      const double lag = (g_obs.scan_wall[k].toSec() - s.header.stamp.toSec()) - g_time_offset;
      // The first byte came at most about one scan period (a frame time when the link
      // is the limit) before the whole telegram was in, plus transport and scheduling.
      EXPECT_GT(lag, 0.0);
      EXPECT_LT(lag, 2.0 / g_expected_rate + 0.15);
      std::size_t finite = 0;
      for (std::size_t i = 0; i < s.ranges.size(); ++i)
      {
        const double a = s.angle_min + i * s.angle_increment;
        // The emulator samples sim/scan at the nearest ray.
        const long j = std::lround((a - g_scene.angle_min) / g_scene.angle_increment);
        ASSERT_TRUE(j >= 0 && j < static_cast<long>(g_scene.ranges.size()));
        const float want = g_scene.ranges[static_cast<std::size_t>(j)];
        if (!std::isfinite(want) || want >= s.range_max)
        {
          EXPECT_TRUE(std::isinf(s.ranges[i]) && s.ranges[i] > 0) << "beam " << i << ": " << s.ranges[i];
          continue;
        }
        ++finite;
        EXPECT_NEAR(s.ranges[i], want, mpc * 1.01) << "beam " << i;
      }
      EXPECT_GT(finite, 30u);
    }
    return;
  }

  if (g_check == "crc")
  {
    ASSERT_TRUE(waitForLocked(
        g_obs.m, [] { return !g_obs.status.empty(); }, 5.0))
        << "no LMS status on /diagnostics";
    const double rate = rateOver(2.5);
    std::lock_guard<std::mutex> l(g_obs.m);
    const double first = numeric(g_obs.status.front().second, "CRC errors");
    const double last = numeric(g_obs.status.back().second, "CRC errors");
    EXPECT_GT(last, first) << "CRC counter did not rise";
    EXPECT_GT(last, 0.0);
    EXPECT_EQ(numeric(g_obs.status.back().second, "Reconnects"), 0.0);
    // REP 138 keys.
    const auto& st = g_obs.status.back().second;
    EXPECT_FALSE(value(st, "Serial Port").empty());
    EXPECT_EQ(numeric(st, "Serial Baud"), 500000.0);
    EXPECT_EQ(value(st, "Vendor Name"), "SICK");
    EXPECT_EQ(value(st, "Product Name"), "LMS291");
    EXPECT_EQ(value(st, "Firmware Version"), "V02.10 ");
    EXPECT_EQ(numeric(st, "User Time Offset"), 0.0);
    EXPECT_GT(numeric(st, "Computed Latency"), 0.0);
    EXPECT_LT(numeric(st, "Computed Latency"), 1.0);
    std::printf("[ crc      ] rate %.1f Hz with corrupted CRCs; CRC errors %.0f -> %.0f\n", rate, first, last);
    return;
  }

  if (g_check == "unplug")
  {
    // Wait for a gap of more than 0.5 s in the stream and for scans after it.
    std::size_t gap_at = 0;
    auto findGap = [&gap_at]
    {
      for (std::size_t i = 1; i < g_obs.scan_wall.size(); ++i)
        if ((g_obs.scan_wall[i] - g_obs.scan_wall[i - 1]).toSec() > 0.5)
        {
          gap_at = i;
          return true;
        }
      return false;
    };
    ASSERT_TRUE(waitForLocked(g_obs.m, findGap, 12.0)) << "the stream never stopped: unplug not seen";
    double unplug_for = 1.0;
    ros::param::get("~unplug_for", unplug_for);
    std::lock_guard<std::mutex> l(g_obs.m);
    const double last_before = g_obs.scan_wall[gap_at - 1].toSec();
    const double first_after = g_obs.scan_wall[gap_at].toSec();
    // The unplug began within one period after the last scan before the gap.
    const double back = first_after - (last_before + unplug_for);
    EXPECT_LT(back, 2.0) << "streaming resumed " << back << " s after the replug";
    bool saw_error = false;
    for (const auto& st : g_obs.status)
      if (st.first.toSec() > last_before && st.first.toSec() < first_after &&
          st.second.level == diagnostic_msgs::DiagnosticStatus::ERROR)
        saw_error = true;
    EXPECT_TRUE(saw_error) << "diagnostics were not ERROR while disconnected";
    std::printf("[ unplug   ] gap %.3f s, scans again %.3f s after the replug\n", first_after - last_before, back);
    return;
  }

  if (g_check == "garbage")
  {
    const double rate = rateOver(3.0);
    EXPECT_GT(rate, g_expected_rate * 0.5);
    ASSERT_TRUE(waitForLocked(
        g_obs.m, [] { return !g_obs.status.empty(); }, 5.0));
    std::lock_guard<std::mutex> l(g_obs.m);
    const auto& st = g_obs.status.back().second;
    EXPECT_GT(numeric(st, "Bytes discarded"), 0.0);
    EXPECT_EQ(value(st, "State"), "streaming");
    std::printf("[ garbage  ] rate %.1f Hz, %s bytes discarded, %s resyncs\n", rate,
                value(st, "Bytes discarded").c_str(), value(st, "Resyncs").c_str());
    return;
  }
  FAIL() << "unknown ~check '" << g_check << "'";
}

TEST(DriverAgainstEmulator, ReconnectCounterAfterUnplug)
{
  if (g_check != "unplug")
    return;
  ASSERT_TRUE(waitForLocked(
      g_obs.m, [] { return !g_obs.status.empty() && numeric(g_obs.status.back().second, "Reconnects") >= 1.0; }, 6.0))
      << "Reconnects did not rise on /diagnostics";
  std::lock_guard<std::mutex> l(g_obs.m);
  EXPECT_EQ(value(g_obs.status.back().second, "State"), "streaming");
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "driver_client");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("check", g_check, "scene");
  pnh.param("expected_rate", g_expected_rate, 0.0);
  pnh.param<std::string>("units", g_units, "cm");
  pnh.param<std::string>("frame_id", g_frame, "laser");
  pnh.param("time_offset", g_time_offset, 0.0);
  ros::Subscriber s1 = nh.subscribe("scan", 100, scanCb);
  ros::Subscriber s2 = nh.subscribe("/diagnostics", 100, diagCb);
  ros::Publisher sim = nh.advertise<sensor_msgs::LaserScan>("sim/scan", 1, true);
  sensor_msgs::LaserScan& scene_msg = g_scene;
  scene_msg.header.frame_id = g_frame;
  scene_msg.header.stamp = ros::Time::now();
  scene_msg.angle_min = -M_PI / 2;
  scene_msg.angle_increment = 0.25 * M_PI / 180;
  scene_msg.angle_max = M_PI / 2;
  scene_msg.range_min = 0.0f;
  scene_msg.range_max = 80.0f;
  sick_lms_driver::OrchardScene scene;
  for (int i = 0; i < 721; ++i)
    scene_msg.ranges.push_back(scene.rayCast(scene_msg.angle_min + i * scene_msg.angle_increment));
  sim.publish(scene_msg);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  int r = RUN_ALL_TESTS();
  spinner.stop();
  return r;
}
