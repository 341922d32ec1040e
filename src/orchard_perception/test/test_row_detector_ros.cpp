/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// rostest client: the row detector (node or nodelet) runs on synthetic scans
// with a static laser mount; checks row_estimate, row_markers, row_grid and
// the diagnostics. Private params: ~lateral, ~heading (the published truth),
// ~method (the detector's), ~timeout (s), ~expect_no_tf, and
// ~expect_unknown_from (m, 0: the lane is clear): the scans carry an
// unreadable object, so the corridor must be unknown from this distance;
// ~min_estimates (20); ~expect_imu: the scans are projected with imu/data
// (diagnostics "IMU" in use) and ground returns were taken out.
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include "orchard_msgs/RowEstimate.h"
#include "test_util.h"

namespace
{
std::mutex g_mutex;
std::set<double> g_scan_stamps;
std::vector<orchard_msgs::RowEstimate> g_estimates;
std::set<std::string> g_marker_ns;
int g_images = 0;
std::string g_image_encoding;
bool g_diag_seen = false;
std::string g_diag_method;
int g_diag_level = -1;
std::string g_diag_message;
std::map<std::string, std::string> g_diag_values;

void scanCb(const sensor_msgs::LaserScan::ConstPtr& m)
{
  std::lock_guard<std::mutex> l(g_mutex);
  g_scan_stamps.insert(m->header.stamp.toSec());
}

void estimateCb(const orchard_msgs::RowEstimate::ConstPtr& m)
{
  std::lock_guard<std::mutex> l(g_mutex);
  g_estimates.push_back(*m);
}

void markerCb(const visualization_msgs::MarkerArray::ConstPtr& m)
{
  std::lock_guard<std::mutex> l(g_mutex);
  for (const auto& mk : m->markers)
    if (mk.action == visualization_msgs::Marker::ADD)
      g_marker_ns.insert(mk.ns);
}

void gridCb(const sensor_msgs::Image::ConstPtr& m)
{
  std::lock_guard<std::mutex> l(g_mutex);
  ++g_images;
  g_image_encoding = m->encoding;
}

void diagCb(const diagnostic_msgs::DiagnosticArray::ConstPtr& m)
{
  std::lock_guard<std::mutex> l(g_mutex);
  for (const auto& s : m->status)
    if (s.name.find("Row detector") != std::string::npos)
    {
      g_diag_seen = true;
      g_diag_level = s.level;
      g_diag_message = s.message;
      for (const auto& kv : s.values)
      {
        g_diag_values[kv.key] = kv.value;
        if (kv.key == "Method")
          g_diag_method = kv.value;
      }
    }
}
}  // namespace

TEST(RowDetectorRos, PublishesEstimatesOfSyntheticScans)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double lateral = 0.0;
  double heading = 0.0;
  double timeout = 30.0;
  std::string method = "grid_hough";
  pnh.param("lateral", lateral, 0.0);
  pnh.param("heading", heading, 0.0);
  pnh.param("timeout", timeout, 30.0);
  pnh.param("method", method, method);

  ros::Subscriber scan_sub = nh.subscribe("scan", 50, scanCb);
  ros::Subscriber est_sub = nh.subscribe("row_estimate", 50, estimateCb);
  ros::Subscriber marker_sub = nh.subscribe("row_markers", 10, markerCb);
  ros::Subscriber grid_sub = nh.subscribe("row_grid", 10, gridCb);
  ros::Subscriber diag_sub = nh.subscribe("/diagnostics", 10, diagCb);

  ros::AsyncSpinner spinner(2);
  spinner.start();
  bool expect_no_tf = false;
  pnh.param("expect_no_tf", expect_no_tf, false);
  if (expect_no_tf)
  {
    // Without the laser mount nothing may be published but diagnostics saying
    // why: until the detector itself reports 20 scans received, and no tf.
    orchard_perception::test::waitFor(timeout,
                                      []
                                      {
                                        std::lock_guard<std::mutex> l(g_mutex);
                                        const auto received = g_diag_values.find("Scans received");
                                        return received != g_diag_values.end() && std::stoul(received->second) >= 20 &&
                                               g_diag_level == diagnostic_msgs::DiagnosticStatus::ERROR;
                                      });
    spinner.stop();
    std::lock_guard<std::mutex> l(g_mutex);
    EXPECT_FALSE(g_scan_stamps.empty());
    ASSERT_EQ(g_diag_values.count("Scans received"), 1u);
    EXPECT_GE(std::stoul(g_diag_values["Scans received"]), 20u);
    EXPECT_TRUE(g_estimates.empty());
    EXPECT_TRUE(g_diag_seen);
    EXPECT_EQ(g_diag_level, diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_NE(g_diag_message.find("tf"), std::string::npos) << g_diag_message;
    return;
  }
  double unknown_from = 0.0;
  pnh.param("expect_unknown_from", unknown_from, 0.0);
  const bool expect_unknown = unknown_from > 0.0;
  int min_estimates = 20;
  pnh.param("min_estimates", min_estimates, 20);
  bool expect_imu = false;
  pnh.param("expect_imu", expect_imu, false);
  int most_ground = 0;
  orchard_perception::test::waitFor(
      timeout,
      [expect_unknown, min_estimates, expect_imu, &most_ground]
      {
        std::lock_guard<std::mutex> l(g_mutex);
        // With an unknown corridor, until the diagnostics have counted it.
        const bool diag_done =
            g_diag_seen && (!expect_unknown || g_diag_level == diagnostic_msgs::DiagnosticStatus::WARN);
        const auto ground = g_diag_values.find("Ground returns taken out (last scan)");
        if (ground != g_diag_values.end())
          most_ground = std::max(most_ground, std::stoi(ground->second));
        return g_estimates.size() >= static_cast<std::size_t>(min_estimates) && g_marker_ns.size() >= 3 &&
               g_images > 0 && diag_done && (!expect_imu || most_ground > 0);
      });
  spinner.stop();

  std::lock_guard<std::mutex> l(g_mutex);
  ASSERT_GE(g_estimates.size(), static_cast<std::size_t>(min_estimates));
  ASSERT_FALSE(g_scan_stamps.empty());
  // The detector's scan subscription may connect before this test's (and one
  // connection may deliver before the other), so only the estimates inside
  // the span of scans this test saw can be matched to one.
  const double first_seen = *g_scan_stamps.begin();
  const double last_seen = *g_scan_stamps.rbegin();
  int valid = 0;
  int matched = 0;
  for (const auto& e : g_estimates)
  {
    EXPECT_EQ(e.header.frame_id, "base_link");
    // Each estimate carries the stamp of the scan it was made from.
    const double stamp = e.header.stamp.toSec();
    if (stamp >= first_seen && stamp <= last_seen)
    {
      EXPECT_EQ(g_scan_stamps.count(stamp), 1u) << e.header.stamp;
      ++matched;
    }
    if (!e.valid)
      continue;
    ++valid;
    EXPECT_TRUE(e.left_valid && e.right_valid);
    EXPECT_NEAR(e.lateral_error, lateral, 0.03);
    EXPECT_NEAR(e.heading_error, heading, 0.5 * M_PI / 180.0);
    EXPECT_NEAR(e.row_width, 3.0 - 0.16, 0.1);
    EXPECT_GT(e.confidence, 0.3);
    if (expect_unknown)
    {
      // Valid, and the corridor unknown (never clear) from the scanner on.
      EXPECT_TRUE(std::isnan(e.obstacle_distance)) << e.obstacle_distance;
      EXPECT_NEAR(e.unknown_distance, unknown_from, 0.1);
    }
    else
    {
      EXPECT_TRUE(std::isinf(e.obstacle_distance) && e.obstacle_distance > 0.0)
          << e.obstacle_distance << " at " << e.header.stamp;
      EXPECT_TRUE(std::isinf(e.unknown_distance) && e.unknown_distance > 0.0) << e.unknown_distance;
    }
  }
  EXPECT_EQ(valid, static_cast<int>(g_estimates.size()));
  EXPECT_GE(matched, 10) << "of " << g_estimates.size() << " estimates";
  EXPECT_EQ(g_marker_ns.count("rows"), 1u);
  EXPECT_EQ(g_marker_ns.count("course"), 1u);
  EXPECT_EQ(g_marker_ns.count("text"), 1u);
  EXPECT_GT(g_images, 0);
  EXPECT_EQ(g_image_encoding, "mono8");
  EXPECT_TRUE(g_diag_seen);
  EXPECT_EQ(g_diag_method, method);
  ASSERT_EQ(g_diag_values.count("Scans with an unknown corridor"), 1u);
  ASSERT_EQ(g_diag_values.count("IMU"), 1u);
  if (expect_imu)
  {
    EXPECT_EQ(g_diag_values["IMU"], "in use");
    EXPECT_NE(g_diag_values["Scans projected with the IMU"], "0");
    EXPECT_GT(most_ground, 10) << "no diagnostics report counted ground returns";
  }
  else
  {
    EXPECT_EQ(g_diag_values["IMU"], "none received");
  }
  if (expect_unknown)
  {
    EXPECT_EQ(g_diag_level, diagnostic_msgs::DiagnosticStatus::WARN);
    EXPECT_NE(g_diag_message.find("unreadable"), std::string::npos) << g_diag_message;
    EXPECT_NE(g_diag_values["Scans with an unknown corridor"], "0");
    EXPECT_NEAR(std::stod(g_diag_values["Last unknown corridor: from (m)"]), unknown_from, 0.1);
    EXPECT_GE(std::stoi(g_diag_values["Last unknown corridor: unreadable beams"]), 2);
  }
  else
  {
    EXPECT_EQ(g_diag_values["Scans with an unknown corridor"], "0");
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_row_detector_ros");
  return RUN_ALL_TESTS();
}
