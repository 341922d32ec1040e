/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_GROUND_PROJECTION_H
#define ORCHARD_PERCEPTION_GROUND_PROJECTION_H

#include <array>
#include <string>
#include <vector>

#include "orchard_perception/line_geometry.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
/**
 * @brief Parameters of the ground projection (the ROS parameters have the
 * same names).
 */
struct GroundConfig
{
  /// m, a return less than this above the ground plane is the ground (or a
  /// weed on it): neither a row nor an obstacle. Covers the ground's own
  /// roughness and the plane's error.
  double ground_clearance = 0.25;
  /// rad, the clearance grows by this much per m of range: the attitude's
  /// error (the IMU's, and the low-passed plane's against the real ground)
  /// lifts or lowers a far return by its range times it (0.3 deg at 30 m:
  /// 0.16 m), so a far ground hit is still ground.
  double ground_angle_tolerance = 0.01;
  /// m, a ground return nearer than this (horizontally, from the laser) is
  /// kept as a return: within it the tractor sees what it saw without the
  /// projection, so a plane tilted into the ground that near is an obstacle
  /// and an obstacle there is never taken out as ground. The default is
  /// beyond the stopping distance from 1.43 m/s (slowdown_decel 0.5 m/s^2:
  /// 2 m, plus the 1 m stop_margin before the front).
  double ground_min_range = 5.0;
  /// s, time constant of the ground plane's attitude: the chassis attitude
  /// low-passed, so that the slope is the ground and the bumps are the
  /// chassis' own tilt against it.
  double ground_time_constant = 4.0;

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief The laser's full pose in the reference frame (base_link, its origin
 * on the ground): position (m) and rotation (row-major 3x3, laser axes in
 * reference axes).
 */
struct Mount3D
{
  std::array<double, 3> t{ { 0.0, 0.0, 0.0 } };
  std::array<double, 9> r{ { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 } };

  /// @brief From a position (m) and REP 103 roll, pitch, yaw (rad; R = Rz(yaw) Ry(pitch) Rx(roll)).
  static Mount3D fromRpy(double x, double y, double z, double roll, double pitch, double yaw);
  /// @return true when the laser's scan plane is parallel to the reference frame's x-y plane.
  bool level() const;
};

/**
 * @brief Projects a scan taken by a tilted scan plane onto the ground plane
 * and takes out the returns from the ground.
 *
 * The chassis attitude (roll, pitch against gravity, REP 103: pitch positive
 * nose down) turns each return into the gravity-levelled frame of base_link
 * (its yaw kept), where its horizontal place is where the tree stands: a
 * rolled chassis carries a scanner 0.7 m up about 5 cm sideways per 4 deg.
 * The ground plane is the attitude low-passed over ground_time_constant (a
 * slope tilts chassis and ground alike; only the tilt against it makes the
 * plane meet the ground), as the plane's upward normal in a frame fixed in
 * yaw (the IMU's heading), so that a headland turn on a slope does not carry
 * the last lane's roll and pitch into the next. A return less than ground_clearance plus its
 * horizontal range times ground_angle_tolerance above that plane is the ground: "nothing in range" (+Inf) when at least
 * ground_min_range away horizontally, else kept as a return. The view ends
 * where the scan plane comes down to ground_clearance (ScanView's ground
 * horizon), so a row is not taken to end where the ground hides it.
 *
 * The projected scan keeps the beam angles: each beam's horizontal bearing
 * differs from its own by second order in the tilt (at most tilt^2 / 4 rad,
 * 0.11 deg at 5 deg of tilt). With a level mount and no attitude the scan
 * is passed through unchanged. Allocates nothing once its buffer has grown.
 */
class GroundProjection
{
public:
  /// @param config must pass GroundConfig::validate() (throws std::invalid_argument).
  explicit GroundProjection(const GroundConfig& config = GroundConfig());

  /**
   * @brief Feeds one attitude reading into the ground plane's low-pass.
   * @param roll, pitch rad, the chassis against gravity.
   * @param yaw rad, the chassis' heading (any fixed reference: only its changes matter).
   * @param stamp s, the reading's time; a reading older than the last restarts the plane from it.
   */
  void addAttitude(double roll, double pitch, double yaw, double stamp);
  /// @brief Forgets the ground plane (the next reading starts it).
  void reset();
  /// @return true once an attitude reading has started the ground plane.
  bool hasGroundPlane() const { return have_plane_; }
  /// @return rad, the ground plane's roll and pitch seen from the last reading's heading (0 before any).
  double groundRoll() const;
  double groundPitch() const;

  /**
   * @brief Projects one scan.
   * @param scan ranges and beam geometry in the laser frame.
   * @param mount the laser's pose in the reference frame.
   * @param with_attitude true: the chassis is at (roll, pitch) (rad) against
   *        gravity and the ground plane is the low-passed attitude; false: the
   *        chassis is taken level on level ground (only the mount's own tilt projects).
   * @param roll, pitch, yaw rad, the chassis attitude (used with with_attitude).
   * @param[out] laser_in_ref the laser's projected pose in the reference frame (m, rad).
   * @return the projected scan (valid until the next call; the input's own
   *         ranges when nothing is tilted).
   */
  ScanView project(const ScanView& scan, const Mount3D& mount, bool with_attitude, double roll, double pitch,
                   double yaw, Pose2D* laser_in_ref);

  /// @return returns of the last scan taken out as ground ("nothing in range").
  int groundReturns() const { return ground_; }
  /// @return returns of the last scan below ground_clearance but nearer than ground_min_range (kept).
  int nearGroundReturns() const { return near_ground_; }
  const GroundConfig& config() const { return config_; }

private:
  GroundConfig config_;
  std::vector<float> ranges_;
  BeamTable beams_;
  bool have_plane_ = false;
  std::array<double, 3> normal_{ { 0.0, 0.0, 1.0 } };  // the plane's upward normal, yaw-fixed frame
  double last_yaw_ = 0.0;
  double last_stamp_ = 0.0;
  int ground_ = 0;
  int near_ground_ = 0;
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_GROUND_PROJECTION_H
