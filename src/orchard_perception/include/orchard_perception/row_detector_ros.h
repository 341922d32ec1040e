/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_ROW_DETECTOR_ROS_H
#define ORCHARD_PERCEPTION_ROW_DETECTOR_ROS_H

#include <array>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <ros/ros.h>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "orchard_msgs/RowEstimate.h"
#include "orchard_perception/ground_projection.h"
#include "orchard_perception/row_detector.h"

namespace orchard_perception
{
/**
 * @brief A ~parameter the node cannot start with; what() is the one line
 * "parameter ~<name>: <problem>".
 */
class BadParameter : public std::invalid_argument
{
public:
  /// @param name the parameter's name, without "~". @param problem what is wrong, e.g. "must be in [0, 1], got 2".
  BadParameter(const std::string& name, const std::string& problem);
  /// @return the parameter's name, without "~".
  const std::string& name() const { return name_; }

private:
  std::string name_;
};

/**
 * @brief ROS wrapper of RowDetector: parameters, tf, topics, diagnostics.
 *
 * Subscribes `scan` and, with `~use_imu`, `imu/data` (the chassis' roll and
 * pitch: each scan is projected onto the ground plane and its ground returns
 * taken out, see GroundProjection); publishes `row_estimate`, `row_markers`
 * and `row_grid` (only while subscribed). The laser mount (its full 3D pose)
 * is looked up in tf once per scan frame_id and re-checked every
 * `~tf_recheck_period` seconds. Callbacks must run on one thread (the nodelet
 * uses its single-threaded handle).
 */
class RowDetectorRos
{
public:
  /**
   * @brief Reads and validates all parameters, then advertises and subscribes.
   * @param nh node handle for topics. @param pnh private handle for `~` parameters.
   * @throws BadParameter naming the first bad parameter.
   */
  RowDetectorRos(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// @brief Reads the `~` parameters into a detector configuration (no ROS I/O besides the reads).
  /// @throws BadParameter naming the first bad parameter.
  static RowDetectorConfig readConfig(const ros::NodeHandle& pnh);
  /// @brief Reads the ground projection's `~` parameters (ground_clearance, ground_angle_tolerance, ground_min_range,
  /// ground_time_constant).
  /// @throws BadParameter naming the first bad parameter.
  static GroundConfig readGroundConfig(const ros::NodeHandle& pnh);

private:
  struct Mount
  {
    Mount3D pose;
    bool ok = false;
    ros::Time checked;
  };

  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  void imuCb(const sensor_msgs::Imu::ConstPtr& msg);
  const Mount* lookupMount(const std::string& frame);
  bool lookupImuMount(const std::string& frame);
  void publishMarkers(const RowEstimateResult& r, const std_msgs::Header& header);
  void setLineMarker(visualization_msgs::Marker* m, const Line& l, bool show, double length);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::unique_ptr<RowDetector> detector_;
  std::unique_ptr<GroundProjection> ground_;
  std::string reference_frame_;
  std::string method_name_;
  double tf_recheck_period_ = 5.0;
  double marker_lifetime_ = 0.3;
  double marker_length_ = 10.0;
  double min_rate_ = 5.0;
  double max_rate_ = 100.0;
  bool use_imu_ = true;
  double imu_timeout_ = 0.1;

  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unordered_map<std::string, Mount> mounts_;

  ros::Subscriber scan_sub_;
  ros::Subscriber imu_sub_;
  ros::Publisher estimate_pub_;
  ros::Publisher marker_pub_;
  ros::Publisher grid_pub_;
  ros::Timer diag_timer_;

  orchard_msgs::RowEstimate estimate_msg_;
  visualization_msgs::MarkerArray markers_;
  cv_bridge::CvImage grid_image_;
  sensor_msgs::Image grid_msg_;
  std::array<char, 160> text_buf_{};

  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> freq_;

  // Statistics for diagnostics.
  static constexpr int kWindow = 100;
  std::array<bool, kWindow> recent_valid_{};
  std::array<bool, kWindow> recent_unknown_{};  // valid, with the corridor unknown
  int recent_count_ = 0;
  int recent_pos_ = 0;
  unsigned long scans_ = 0;
  unsigned long corrupt_ = 0;
  unsigned long tf_failures_ = 0;
  unsigned long published_ = 0;
  unsigned long unknown_scans_ = 0;
  int last_unknown_beams_ = 0;
  double last_unknown_distance_ = std::numeric_limits<double>::quiet_NaN();
  std::string last_failure_;
  // The last IMU readings (s, rad), oldest first from imu_next_ once full; a
  // scan is projected with the attitude interpolated at its stamp.
  struct ImuSample
  {
    double stamp;
    double roll;
    double pitch;
    double yaw;
  };
  static constexpr int kImuRing = 64;
  static constexpr double kImuMountRetry = 0.5;  ///< s, between lookups of an IMU mount tf had not
  bool attitudeAt(double stamp, double* roll, double* pitch, double* yaw) const;
  std::array<ImuSample, kImuRing> imu_ring_{};
  int imu_count_ = 0;
  int imu_next_ = 0;
  bool imu_seen_ = false;
  unsigned long imu_without_orientation_ = 0;
  unsigned long imu_no_tf_ = 0;
  // The IMU's mount (static): its frame, its rotation into the reference
  // frame, and when it was last looked up.
  std::string imu_frame_;
  tf2::Quaternion imu_in_ref_{ 0.0, 0.0, 0.0, 1.0 };
  bool imu_mount_ok_ = false;
  ros::Time imu_mount_checked_;
  unsigned long scans_with_imu_ = 0;
  unsigned long scans_imu_stale_ = 0;
  bool last_scan_with_imu_ = false;
  int last_ground_returns_ = 0;
  std::string tf_error_;
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_ROW_DETECTOR_ROS_H
