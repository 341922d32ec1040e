/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * rostest client: the driver on simulated time against lms2xx_emulator on a pty.
 * This node is the simulator's clock: it publishes /clock in steps, every ~clock_period
 * wall seconds, at ~time_scale simulated seconds per wall second. Every scan's stamp must
 * lie where the telegram's first byte arrived in simulated time: its age at reception is
 * the wall age (the telegram's wire time plus a little latency) times ~time_scale, never
 * negative, never just the wall age.
 */
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>

#include "test_util.h"

namespace
{
using Steady = std::chrono::steady_clock;

constexpr double kSimStart = 1000.0;  // simulated time when the clock starts [s]

double g_scale = 3.0;           // simulated s per wall s
double g_clock_period = 0.005;  // wall s between /clock messages
double g_wire_time = 0.0;       // wall s from a telegram's first byte to its last
double g_latency = 0.010;       // wall s: read slice, decode and delivery after the last byte
double g_tolerance = 0.03;      // simulated s: one /clock step plus its transport
int g_scans = 20;
Steady::time_point g_t0;

/// The simulator's continuous time at wall time @p t [s]; /clock carries it in steps.
double simAt(Steady::time_point t) { return kSimStart + g_scale * std::chrono::duration<double>(t - g_t0).count(); }

struct Received
{
  double stamp = 0.0;  // header.stamp [s, simulated]
  double sim = 0.0;    // simulated time at reception [s]
};

std::mutex g_m;
std::vector<Received> g_received;

void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  const double sim = simAt(Steady::now());
  std::lock_guard<std::mutex> l(g_m);
  g_received.push_back(Received{ msg->header.stamp.toSec(), sim });
}

TEST(DriverOnSimTime, StampAgeIsWireTimeInSimSeconds)
{
  sick_lms_driver::test::waitForLocked(
      g_m, [] { return static_cast<int>(g_received.size()) >= g_scans; }, 30.0, 0.01);
  std::lock_guard<std::mutex> l(g_m);
  ASSERT_GE(static_cast<int>(g_received.size()), g_scans) << "too few scans on 'scan'";
  // The first byte came at least the wire time (less one write slice of the emulator and
  // one byte-time estimate) before reception, and at most the wire time plus latency.
  const double min_age = g_scale * (g_wire_time - 0.005);
  const double max_age = g_scale * (g_wire_time + g_latency) + g_tolerance;
  double sum = 0.0;
  double lo = 1e9;
  double hi = -1e9;
  for (std::size_t k = 0; k < g_received.size(); ++k)
  {
    const Received& r = g_received[k];
    const double age = r.sim - r.stamp;
    EXPECT_GT(r.stamp, 0.0) << "scan " << k;
    EXPECT_LE(r.stamp, r.sim) << "scan " << k << " stamped after its reception";
    EXPECT_GE(age, min_age) << "scan " << k << ": simulated age " << age << " s, the wall age is " << g_wire_time
                            << " s or more, i.e. at least " << min_age << " s at x" << g_scale;
    EXPECT_LE(age, max_age) << "scan " << k << ": simulated age " << age << " s";
    sum += age;
    lo = std::min(lo, age);
    hi = std::max(hi, age);
  }
  std::printf(
      "[ sim age  ] %zu scans: stamp age at reception %.3f..%.3f s (mean %.3f) simulated; "
      "accepted %.3f..%.3f s (wire time %.4f s x %.1f)\n",
      g_received.size(), lo, hi, sum / g_received.size(), min_age, max_age, g_wire_time, g_scale);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_clock_client");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int baud = 38400;
  int frame_bytes = 0;
  pnh.param("time_scale", g_scale, g_scale);
  pnh.param("clock_period", g_clock_period, g_clock_period);
  pnh.param("baud", baud, baud);
  pnh.param("frame_bytes", frame_bytes, frame_bytes);
  pnh.param("latency", g_latency, g_latency);
  pnh.param("tolerance", g_tolerance, g_tolerance);
  pnh.param("scans", g_scans, g_scans);
  if (frame_bytes <= 0 || baud <= 0)
  {
    std::fprintf(stderr, "~frame_bytes and ~baud must be positive\n");
    return 2;
  }
  g_wire_time = frame_bytes * 10.0 / baud;  // 8N1: 10 bits per byte

  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  g_t0 = Steady::now();
  std::atomic<bool> run{ true };
  std::thread clock_thread(
      [&run, &clock_pub]
      {
        rosgraph_msgs::Clock c;
        Steady::time_point next = g_t0;
        while (run)
        {
          c.clock.fromSec(simAt(Steady::now()));
          clock_pub.publish(c);
          next += std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(g_clock_period));
          std::this_thread::sleep_until(next);
        }
      });
  ros::Subscriber sub = nh.subscribe("scan", 100, scanCb);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int r = RUN_ALL_TESTS();
  spinner.stop();
  run = false;
  clock_thread.join();
  return r;
}
