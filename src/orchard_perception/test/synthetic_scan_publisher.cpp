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
// dazzling vest). ~pitch_amplitude_deg (0: a level plane, cast in 2D): the
// chassis pitches by this much, nose down first, with ~pitch_period (s) on
// level ground, the laser ~laser_z (m) above base_link: the scans are cast in
// 3D and meet the ground; ~imu (bool) publishes that attitude on imu/data at
// each scan's stamp, in ~imu_frame (default base_link) turned ~imu_roll,
// ~imu_pitch, ~imu_yaw (rad) on the chassis (it must match the static tf).
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <ros/ros.h>

#include <sensor_msgs/Imu.h>
#include <tf2/LinearMath/Quaternion.h>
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
  double laser_z = 0.7;
  double pitch_amplitude_deg = 0.0;
  double pitch_period = 2.0;
  bool imu = false;
  pnh.param("laser_z", laser_z, laser_z);
  pnh.param("pitch_amplitude_deg", pitch_amplitude_deg, 0.0);
  pnh.param("pitch_period", pitch_period, pitch_period);
  pnh.param("imu", imu, false);
  std::string imu_frame = "base_link";
  double imu_roll = 0.0;
  double imu_pitch = 0.0;
  double imu_yaw = 0.0;
  pnh.param("imu_frame", imu_frame, imu_frame);
  pnh.param("imu_roll", imu_roll, 0.0);
  pnh.param("imu_pitch", imu_pitch, 0.0);
  pnh.param("imu_yaw", imu_yaw, 0.0);
  tf2::Quaternion imu_mount;
  imu_mount.setRPY(imu_roll, imu_pitch, imu_yaw);
  const orchard_perception::Mount3D mount =
      orchard_perception::Mount3D::fromRpy(sp.laser.x, sp.laser.y, laser_z, 0.0, 0.0, sp.laser.yaw);

  std::mt19937 rng(static_cast<unsigned>(seed));
  std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
  const int object = unreadable_ahead > 0.0 ? static_cast<int>(circles.size()) : -1;
  if (object >= 0)
    circles.push_back(syn::laneCircle(lp, syn::laserAlong(lp, sp) + unreadable_ahead, 0.0, 0.25));
  std::vector<int> hit;
  ros::Publisher pub = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  ros::Publisher imu_pub;
  sensor_msgs::Imu imu_msg;
  if (imu)
  {
    imu_pub = nh.advertise<sensor_msgs::Imu>("imu/data", 10);
    imu_msg.header.frame_id = imu_frame;
  }
  // With ~imu, no scan before a subscriber (the detector) hears the attitude:
  // scans without it would be taken as level.
  while (imu && ros::ok() && imu_pub.getNumSubscribers() == 0)
    ros::Duration(0.05).sleep();
  const ros::Time start = ros::Time::now();
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = frame_id;
  std::vector<float> ranges;
  orchard_perception::ScanView view;
  ros::Rate r(rate);
  while (ros::ok())
  {
    const ros::Time now = ros::Time::now();
    if (pitch_amplitude_deg != 0.0)
    {
      const double pitch =
          pitch_amplitude_deg * M_PI / 180.0 * std::sin(2.0 * M_PI * (now - start).toSec() / pitch_period);
      syn::castScan3D(circles, mount, 0.0, pitch, 0.0, 0.0, sp.resolution, sp.noise, &rng, &ranges, &view);
      if (imu)
      {
        imu_msg.header.stamp = now;
        // the IMU frame's attitude: the chassis' times the mount's rotation
        tf2::Quaternion chassis;
        chassis.setRPY(0.0, pitch, 0.0);
        const tf2::Quaternion q = chassis * imu_mount;
        imu_msg.orientation.x = q.x();
        imu_msg.orientation.y = q.y();
        imu_msg.orientation.z = q.z();
        imu_msg.orientation.w = q.w();
        imu_pub.publish(imu_msg);
      }
    }
    else
    {
      syn::castScan(circles, sp, &rng, &ranges, &view, &hit);
      for (std::size_t i = 0; i < ranges.size(); ++i)
        if (object >= 0 && hit[i] == object)
          ranges[i] = std::numeric_limits<float>::quiet_NaN();
    }
    msg.header.stamp = now;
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
