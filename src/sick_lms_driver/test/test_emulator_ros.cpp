/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * lms2xx_emulator as a ROS node: the built-in scene before any sim/scan, then
 * the ranges of sim/scan, ~baud, ~unplug closing and re-linking the pty, and the
 * counters on /diagnostics.
 */
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64.h>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/emulator.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"
#include "test_util.h"

using namespace sick_lms_driver;

namespace
{

std::string g_link;

bool waitForLink(bool present, double timeout) { return test::waitForPath(g_link, present, timeout); }

/// One full scan (30h 01h) decoded to counts; empty on timeout.
std::vector<uint16_t> requestScan(test::HostClient& host)
{
  const std::vector<uint8_t> b0 = host.ask(makeRequestValues(kValuesFullScan), kReplyValues, 2.0);
  ScanData s;
  if (b0.empty() || !decodeScan(TelegramView(b0.data(), b0.size(), true), 0, &s))
    return {};
  return std::vector<uint16_t>(s.counts.begin(), s.counts.begin() + s.size);
}

}  // namespace

TEST(EmulatorRos, SceneThenSimScanThenUnplug)
{
  ros::NodeHandle nh;
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("sim/scan", 1, true);
  ros::Publisher unplug_pub = nh.advertise<std_msgs::Float64>("emulator/unplug", 1);
  ASSERT_TRUE(waitForLink(true, 15.0)) << g_link;
  test::HostClient host;
  ASSERT_TRUE(host.open(g_link, 38400));

  // ~baud = 38400 and the built-in scene while nothing was published.
  std::vector<uint16_t> counts = requestScan(host);
  ASSERT_EQ(counts.size(), 361u);
  OrchardScene scene;
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    const float want = scene.rayCast(-M_PI / 2 + i * 0.5 * M_PI / 180);
    if (std::isinf(want))
      EXPECT_EQ(counts[i], 8183) << i;
    else
      EXPECT_NEAR(counts[i] * 0.01, want, 0.006) << i;
  }

  // A 1-degree sim/scan: 4 m left half, 6 m right half, one ray without return.
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = "laser";
  msg.angle_min = -M_PI / 2;
  msg.angle_increment = M_PI / 180;
  msg.angle_max = M_PI / 2;
  msg.range_min = 0.1f;
  msg.range_max = 80.0f;
  for (int i = 0; i <= 180; ++i)
    msg.ranges.push_back(i == 90 ? std::numeric_limits<float>::infinity() : (i < 90 ? 6.0f : 4.0f));
  scan_pub.publish(msg);
  int requests = 0;
  ASSERT_TRUE(test::waitFor(
      [&]
      {
        ++requests;
        counts = requestScan(host);
        return counts.size() == 361u && counts[0] == 600;
      },
      10.0, 0.05));
  const int requests_made = 1 + requests;
  EXPECT_EQ(counts[10], 600);
  EXPECT_EQ(counts[180], 8183);  // straight ahead: no return
  EXPECT_EQ(counts[360], 400);

  // /diagnostics: the counters (requested scans are no B0h stream: none sent).
  std::mutex diag_mutex;
  std::map<std::string, std::string> diag;
  std::string diag_message;
  ros::Subscriber diag_sub =
      nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10,
                                                     [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m)
                                                     {
                                                       for (const auto& st : m->status)
                                                       {
                                                         if (st.name != "emulator: LMS 2xx emulator")
                                                           continue;
                                                         std::lock_guard<std::mutex> lock(diag_mutex);
                                                         diag_message = st.message;
                                                         for (const auto& kv : st.values)
                                                           diag[kv.key] = kv.value;
                                                       }
                                                     });
  test::waitForLocked(
      diag_mutex, [&] { return diag.count("Requests") && std::stoi(diag["Requests"]) >= requests_made; }, 5.0, 0.05);
  {
    std::lock_guard<std::mutex> lock(diag_mutex);
    ASSERT_TRUE(diag.count("Requests")) << "no emulator status on /diagnostics";
    EXPECT_GE(std::stoi(diag["Requests"]), requests_made);
    EXPECT_EQ(diag["Scans sent"], "0");
    EXPECT_EQ(diag["Device baud"], "38400");
    EXPECT_EQ(diag_message, "linked");
  }

  // ~unplug: the link goes away and comes back.
  host.close();
  std_msgs::Float64 u;
  u.data = 1.0;
  test::waitFor([&] { return unplug_pub.getNumSubscribers() > 0; }, 10.0, 0.02);
  unplug_pub.publish(u);
  EXPECT_TRUE(waitForLink(false, 3.0));
  EXPECT_TRUE(waitForLink(true, 3.0));
  ASSERT_TRUE(host.open(g_link, 38400));
  EXPECT_EQ(requestScan(host).size(), 361u);
  host.close();
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_emulator_ros");
  ros::NodeHandle pnh("~");
  pnh.getParam("link", g_link);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
