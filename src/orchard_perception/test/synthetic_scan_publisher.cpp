/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Test helper node: publishes synthetic two-row orchard scans on `scan`.
// Private params: ~lateral (m), ~heading (rad), ~row_width (m), ~resolution_deg,
// ~noise (m), ~rate (Hz), ~frame_id, ~seed, and the laser mount the scans are
// cast from: ~laser_x, ~laser_y (m), ~laser_yaw (rad) (it must match the static tf).
// ~unreadable_ahead (m, 0: none): a round object (0.25 m radius) on the lane
// centreline this far ahead of the laser whose every beam reads NaN (a
// dazzling vest).
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <ros/ros.h>

#include <sensor_msgs/LaserScan.h>

#include "synthetic_orchard.h"

namespace syn = orchard_perception::synthetic;

int main(int argc, char** argv)
{
  ros::init(argc, argv, "synthetic_scan_publisher");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  syn::LaneParams lp;
  syn::ScanParams sp;
  double resolution_deg = 1.0;
  double rate = 20.0;
  int seed = 1;
  std::string frame_id = "laser";
  pnh.param("lateral", lp.lateral, 0.0);
  pnh.param("heading", lp.heading, 0.0);
  pnh.param("row_width", lp.row_width, 3.0);
  pnh.param("resolution_deg", resolution_deg, 1.0);
  pnh.param("noise", sp.noise, 0.0);
  pnh.param("rate", rate, 20.0);
  pnh.param("seed", seed, 1);
  pnh.param("frame_id", frame_id, frame_id);
  pnh.param("laser_x", sp.laser.x, 1.8);
  pnh.param("laser_y", sp.laser.y, 0.0);
  pnh.param("laser_yaw", sp.laser.yaw, 0.0);
  double unreadable_ahead = 0.0;
  pnh.param("unreadable_ahead", unreadable_ahead, 0.0);
  sp.resolution = resolution_deg * M_PI / 180.0;

  std::mt19937 rng(static_cast<unsigned>(seed));
  std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
  const int object = unreadable_ahead > 0.0 ? static_cast<int>(circles.size()) : -1;
  if (object >= 0)
    circles.push_back(syn::laneCircle(lp, syn::laserAlong(lp, sp) + unreadable_ahead, 0.0, 0.25));
  std::vector<int> hit;
  ros::Publisher pub = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = frame_id;
  std::vector<float> ranges;
  orchard_perception::ScanView view;
  ros::Rate r(rate);
  while (ros::ok())
  {
    syn::castScan(circles, sp, &rng, &ranges, &view, &hit);
    for (std::size_t i = 0; i < ranges.size(); ++i)
      if (object >= 0 && hit[i] == object)
        ranges[i] = std::numeric_limits<float>::quiet_NaN();
    msg.header.stamp = ros::Time::now();
    msg.angle_min = static_cast<float>(view.angle_min);
    msg.angle_increment = static_cast<float>(view.angle_increment);
    msg.angle_max = static_cast<float>(view.angle_min + (ranges.size() - 1) * view.angle_increment);
    msg.range_min = static_cast<float>(view.range_min);
    msg.range_max = static_cast<float>(view.range_max);
    msg.scan_time = static_cast<float>(1.0 / rate);
    msg.ranges = ranges;
    pub.publish(msg);
    ros::spinOnce();
    r.sleep();
  }
  return 0;
}
