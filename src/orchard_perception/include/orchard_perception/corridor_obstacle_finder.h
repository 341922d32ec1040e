/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_CORRIDOR_OBSTACLE_FINDER_H
#define ORCHARD_PERCEPTION_CORRIDOR_OBSTACLE_FINDER_H

#include <limits>
#include <string>

#include "orchard_perception/line_geometry.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
/**
 * @brief Parameters of the corridor obstacle finder (part of
 * RowDetectorConfig; the ROS parameters have the same names).
 */
struct CorridorConfig
{
  double corridor_margin = 0.3;  ///< m, the obstacle corridor stays this far inside each row line
  /// The corridor also stays this many of a row line's RMS residuals
  /// inside it: the faces of wide crowns, fitted by the line, bulge past it
  /// by about that much (4: about the refinement's own inlier gate of 4
  /// robust sigmas, the returns it counts as the row's). 0: corridor_margin alone.
  double corridor_margin_rms = 4.0;
  int obstacle_min_points = 2;  ///< returns an obstacle cluster needs at least
  /// m, a larger range jump between consecutive corridor returns splits clusters.
  double obstacle_cluster_radius = 0.15;
  /// m, a corridor cluster is an obstacle when its width (chord across the
  /// beams from its first to its last return) is at least this: weeds (a few
  /// cm) never are, a post or a person is.
  double obstacle_min_width = 0.12;
  /// m, an unreadable beam (NaN, -Inf, below range_min) hides the corridor
  /// when its ray, followed from the laser to range_max, runs at least this
  /// far along the lane inside the corridor; obstacle_min_points such beams in
  /// a row make the corridor unknown. Sideways beams that only cross the
  /// corridor beside the scanner do not.
  double unknown_min_depth = 0.5;
  /// The vehicle, in the reference frame (x forward): a return must lie
  /// within its reach (see the class comment), however the lane's lines were
  /// fitted; one within its body's width ahead is in its way, however the
  /// row lines close in. vehicle_half_width 0: the lane corridor alone.
  double vehicle_front = 0.0;        ///< m, reference-frame x of the vehicle's front
  double vehicle_half_width = 0.0;   ///< m, half the vehicle's width; 0: no vehicle
  double vehicle_turn_radius = 0.0;  ///< m, the vehicle's smallest turning radius

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/// @brief What the corridor holds.
struct CorridorResult
{
  /// m along the lane to the nearest obstacle's nearest return; +Inf when
  /// clear; NaN when the corridor is unknown.
  double obstacle_distance = std::numeric_limits<double>::infinity();
  /// m along the lane to where the unreadable stretch begins (the nearest
  /// point of the unreadable rays inside the corridor); +Inf when readable.
  double unknown_distance = std::numeric_limits<double>::infinity();
  int unknown_beams = 0;  ///< unreadable beams that made the corridor unknown (0 when readable)
  /// m along the lane to the nearest obstacle found, whether or not
  /// unreadable beams also hide part of the corridor; +Inf when none.
  double nearest_obstacle = std::numeric_limits<double>::infinity();
};

/**
 * @brief Finds obstacles in the lane corridor ahead, and whether unreadable
 * beams hide it.
 *
 * The corridor is the part of the lane ahead of the centreline's foot
 * (along-lane coordinate t > 0) within row_width / 2 - corridor_margin of the
 * centreline and, with the two row lines given, corridor_margin inside each
 * of them, or corridor_margin_rms of the line's RMS residuals where that is
 * more (a row of wide crowns, its line fitted through their bulging faces). Clusters are runs of corridor returns in
 * consecutive beams (one beam without a return may lie inside, and so may any number of unreadable beams, which can be
 * the object's own surface); a return outside the corridor, a gap of two or more beams without a return that are not
 * all unreadable, or a range jump larger than obstacle_cluster_radius ends a run. A cluster of at least
 * obstacle_min_points returns is an obstacle when its chord across the beams (first to last return) is at least
 * obstacle_min_width: its width, not its depth, which range noise inflates.
 *
 * With the two row lines given, a cluster that runs on into a row's own
 * returns (the next or previous return, one or two beams on and within
 * obstacle_cluster_radius in range, lies on a row's side of its line's inset)
 * is that row's geometry, a crown bulging from the row, and not an obstacle,
 * unless one of its returns lies within the body's width (below). Something
 * standing free in the lane has a range jump on both sides.
 *
 * With vehicle_half_width > 0 a corridor return at (x, y) in the reference
 * frame also has to lie within the vehicle's reach: |y| < vehicle_half_width +
 * corridor_margin + R - sqrt(R^2 - a^2), a = x - vehicle_front ahead of the
 * front (a <= 0: no extra), R = vehicle_turn_radius (a >= R: no limit): the
 * sideways swing of base_link's path on its tightest circle. Beside and just
 * ahead of the front the lane corridor of a poorly fitted centreline reaches
 * over the row's trunks; a lane-following vehicle does not. The band is a
 * statement about lane following: at full lock the front corners sweep wider
 * (hypot(front, R + half width) around the turning centre), so a vehicle
 * steered hard beside something within the band's margin is not covered.
 * A return within the body's width (|y| < vehicle_half_width) is never
 * excluded by the row lines.
 *
 * Unreadable beams (NaN, -Inf, below range_min: REP 117 "no measurement" and
 * "too close") may hide anything along their rays. A beam whose ray from the
 * laser to range_max (the grid's edge without one) runs at least
 * unknown_min_depth along the lane inside the corridor looks into it;
 * obstacle_min_points of those in a row make the corridor unknown, unless
 * they lie inside an obstacle cluster (they are then that obstacle). +Inf and
 * ranges beyond range_max are "nothing in range": clear.
 * Allocates nothing.
 */
class CorridorObstacleFinder
{
public:
  /// @param config must pass CorridorConfig::validate() (throws std::invalid_argument).
  explicit CorridorObstacleFinder(const CorridorConfig& config = CorridorConfig());

  /**
   * @brief Searches the corridor of one scan.
   * @param centre the lane's centreline in the reference frame (rad, m).
   * @param row_width m, the lane's row width; a corridor narrower than 0 is clear.
   * @param scan the scan, in the laser frame.
   * @param laser_in_ref pose of the laser in the reference frame (m, rad).
   * @param rasterizer holding this scan's points and beam table (rasterize() was
   *        called on scan with laser_in_ref); its grid bounds rays without range_max.
   * @param left, right the lane's two row lines (reference frame), or null:
   *        given, a return must also lie corridor_margin (or corridor_margin_rms
   *        times the line's rms, if more) inside each of them,
   *        where they are (two lines fitted a few degrees apart close in
   *        ahead, and a corridor of the width at the foot would reach over
   *        the canopies there).
   * @return distances (m) along the centreline from its foot.
   */
  CorridorResult search(const Line& centre, double row_width, const ScanView& scan, const Pose2D& laser_in_ref,
                        const ScanRasterizer& rasterizer, const Line* left = nullptr,
                        const Line* right = nullptr) const;

  const CorridorConfig& config() const { return config_; }

  /**
   * @brief Whether the vehicle can reach the reference-frame point (x, y) (m)
   * with the margin (see the class comment): always true with vehicle_half_width 0.
   */
  bool reachable(double x, double y) const;

private:
  CorridorConfig config_;
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_CORRIDOR_OBSTACLE_FINDER_H
