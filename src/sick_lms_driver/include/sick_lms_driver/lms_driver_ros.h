/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_LMS_DRIVER_ROS_H
#define SICK_LMS_DRIVER_LMS_DRIVER_ROS_H

#include <atomic>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include "sick_lms_driver/bad_parameter.h"
#include "sick_lms_driver/lms_driver.h"
#include "sick_lms_driver/stamp_clock.h"

namespace sick_lms_driver
{
/**
 * The driver node's parameters (private, ~name) with their defaults, the one place
 * these are stated: config/lms_driver.yaml holds the same values (test_driver_bad_param
 * checks it) and the README's table is checked against that file.
 */
struct LmsDriverParams
{
  /// ~serial_port, ~serial_baud, ~angle, ~resolution, ~units, ~address, ~baud_attempts
  LmsDriverConfig config;
  std::string frame_id = "laser";          ///< ~frame_id: header.frame_id of `scan`
  double time_offset = 0.0;                ///< ~time_offset [s of ROS time], within (-1, 1)
  std::string line_clock = "wall";         ///< ~line_clock: "wall" or "ros" (the line is paced on ROS time)
  double diagnostic_tolerance = 0.25;      ///< ~diagnostic_tolerance: fraction below the expected rate still OK
  std::string port_param = "serial_port";  ///< the name ~serial_port was read from (or the deprecated ~port)
  std::string baud_param = "serial_baud";  ///< the name ~serial_baud was read from (or the deprecated ~baud)
};

/**
 * Reads and checks the driver's parameters; an unset one keeps its LmsDriverParams default.
 * The deprecated ~port and ~baud are read when ~serial_port / ~serial_baud are unset (one
 * WARN line each).
 * @param pnh         node handle of the parameters (the node's private one)
 * @param names_read  if not null: receives every parameter name read (the names in force)
 * @return the parameters
 * @throws BadParameter naming the first bad parameter
 */
LmsDriverParams readLmsDriverParams(ros::NodeHandle& pnh, std::vector<std::string>* names_read = nullptr);

/**
 * ROS wrapper of LmsDriver: reads the ~parameters, publishes `scan`
 * (sensor_msgs/LaserScan) and /diagnostics. Holds no protocol logic.
 *
 * Parameters (private): see LmsDriverParams (the names and defaults) and
 * readLmsDriverParams (the deprecated ~port and ~baud).
 *
 * Also publishes ~status (diagnostic_msgs/DiagnosticStatus, latched: the LMS status
 * task's level, summary and key values, on change and at 1 Hz) and scan_rate
 * (std_msgs/Float64, latched: the expected scan rate at the line rate run at [Hz]).
 * While the status byte reports an error (implausible values, level >= 3) no scan is
 * published (counted as withheld): a consumer's staleness check then stops on it.
 *
 * Stamping: header.stamp = ros::Time::now() - (rate * age + ~time_offset), where age
 * is the first byte's age on the steady clock at the callback and rate is the ROS
 * clock's seconds per steady second (StampClock): exactly 1 on wall time, measured over
 * at least 0.5 s on sim time. Never later than now; a scan that cannot be stamped (no
 * /clock yet, or on sim time before the rate is measured after a start or a clock jump)
 * is dropped and counted.
 */
class LmsDriverRos
{
public:
  /**
   * Reads the parameters, advertises `scan` and starts the driver thread.
   * @param nh node handle for `scan`
   * @param pnh private node handle for the ~parameters
   * @throws BadParameter naming the first bad parameter
   */
  LmsDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// Stops the driver thread (bounded) before the publisher goes away.
  ~LmsDriverRos();

private:
  void scanCallback(const LmsScan& scan);
  void statusTask(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnosticsTimer(const ros::TimerEvent&);
  /// The status task's level and summary for a snapshot.
  void summarize(const LmsDriverStatus& s, uint8_t* level, std::string* summary) const;
  /// Follows the line rate actually run at: expected rate, frequency band, scan_rate, the fallback log line.
  void followBaud(const LmsDriverStatus& s);
  void publishStatus(const LmsDriverStatus& s);

  /// The parameters read at start-up.
  const LmsDriverParams params_;
  const LmsDriverConfig config_;  // params_.config
  const bool line_on_ros_time_;   // ~line_clock "ros": the line is paced on ROS time
  double expected_rate_ = 0.0;
  double min_freq_ = 0.0;
  double max_freq_ = 0.0;

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::DiagnosedPublisher<sensor_msgs::LaserScan>> scan_pub_;
  ros::Timer diag_timer_;
  /// Fields common to every published scan (frame, range limits).
  sensor_msgs::LaserScan scan_template_;
  /// Converts first-byte ages to ROS time; used by the driver thread only.
  StampClock stamp_clock_;
  /// Scans dropped because the ROS clock could not stamp them (sim time before /clock,
  /// or its rate not yet measured).
  std::atomic<uint64_t> unstamped_scans_{ 0 };
  /// The ROS clock's rate used for the newest scan [ROS s per steady s]; NaN while unknown.
  std::atomic<double> clock_rate_{ std::numeric_limits<double>::quiet_NaN() };
  std::atomic<uint64_t> clock_jumps_{ 0 };
  /// Steady-clock age of the newest published scan's first byte at its callback [s]; NaN before one.
  std::atomic<double> computed_latency_{ std::numeric_limits<double>::quiet_NaN() };
  std::string hardware_id_;
  /// Scans not published because the status byte reported an error.
  std::atomic<uint64_t> withheld_scans_{ 0 };
  ros::Publisher status_pub_;
  ros::Publisher rate_pub_;
  int rate_baud_ = 0;  // line rate scan_rate and the frequency band were set for [Bd]
  bool fallback_logged_ = false;
  std::string status_sent_;  // level + summary of the last ~status
  ros::WallTime status_sent_t_;
  std::unique_ptr<LmsDriver> driver_;
};

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_LMS_DRIVER_ROS_H
