/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_SCAN_RASTERIZER_H
#define ORCHARD_PERCEPTION_SCAN_RASTERIZER_H

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "orchard_perception/line_geometry.h"

namespace orchard_perception
{
/**
 * @brief A read-only view of one planar laser scan (the fields of
 * sensor_msgs/LaserScan the detector needs), in the laser frame.
 *
 * Beam i has the angle angle_min + i * angle_increment (rad, 0 ahead, CCW).
 * REP 117: NaN, +/-Inf and values outside [range_min, range_max] are not
 * returns and are skipped.
 */
struct ScanView
{
  const float* ranges = nullptr;  ///< m, count values
  std::size_t count = 0;
  double angle_min = 0.0;                                      ///< rad
  double angle_increment = 0.0;                                ///< rad
  double range_min = 0.0;                                      ///< m
  double range_max = std::numeric_limits<double>::infinity();  ///< m
  /// The ground horizon of a tilted scan plane (GroundProjection), in the
  /// reference frame: the plane is ground_c + ground_cx x + ground_cy y (m)
  /// above the ground's clearance at (x, y) (m), and sees nothing where that
  /// is below 0. The defaults (1, 0, 0): a level plane, no horizon.
  double ground_c = 1.0;
  double ground_cx = 0.0;  ///< m per m
  double ground_cy = 0.0;  ///< m per m
};

/**
 * @brief Extent and resolution of the occupancy grid, in the reference frame.
 *
 * Cell (row, col) covers x in [x_min + col * cell_size, x_min + (col + 1) * cell_size)
 * and y in (y_max - (row + 1) * cell_size, y_max - row * cell_size]: columns run
 * forward (+x), rows run to the right (-y), so image "up" is the vehicle's left.
 */
struct GridConfig
{
  double cell_size = 0.1;  ///< m, > 0
  double x_min = 0.0;      ///< m
  double x_max = 12.0;     ///< m, > x_min
  double y_min = -5.0;     ///< m
  double y_max = 5.0;      ///< m, > y_min

  /// @brief Empty string when usable, else a description of the first bad field.
  std::string validate() const;
};

/**
 * @brief cos / sin of each beam angle of a scan (laser frame), computed
 * again only when the scan's geometry (count, angle_min, angle_increment)
 * changes.
 */
class BeamTable
{
public:
  /// @brief Makes the table match the scan's geometry (allocates only when the count grows).
  void update(const ScanView& scan);
  const std::vector<float>& cos() const { return cos_; }
  const std::vector<float>& sin() const { return sin_; }

private:
  std::vector<float> cos_;
  std::vector<float> sin_;
  std::size_t count_ = 0;
  double angle_min_ = std::numeric_limits<double>::quiet_NaN();
  double angle_increment_ = std::numeric_limits<double>::quiet_NaN();
};

/**
 * @brief One scan return expressed in the reference frame.
 */
struct ScanPoint
{
  float x;      ///< m, reference frame
  float y;      ///< m, reference frame
  float range;  ///< m, d_i as measured in the laser frame
  float ux;     ///< unit ray direction from the laser, reference frame
  float uy;
  std::uint32_t beam;  ///< index of the beam in the scan
  bool in_grid;        ///< true when the point fell inside the grid extent
};

/**
 * @brief Turns scans into a binary CV_8U grid (255 = at least one return in
 * the cell) in a reference frame, and keeps the returns as points.
 *
 * The grid and the point buffer are allocated once and reused by each call;
 * beam cosines/sines are cached while the scan geometry stays the same.
 */
class ScanRasterizer
{
public:
  /// @param config grid extent; must pass GridConfig::validate() (throws std::invalid_argument).
  explicit ScanRasterizer(const GridConfig& config = GridConfig());

  /**
   * @brief Rasterises one scan.
   * @param scan ranges and beam geometry, in the laser frame.
   * @param laser_in_ref pose of the laser frame in the reference frame (m, rad).
   * @return the grid (rows() x cols(), CV_8U), valid until the next call.
   */
  const cv::Mat& rasterize(const ScanView& scan, const Pose2D& laser_in_ref);

  /// @return the grid of the last call.
  const cv::Mat& grid() const { return grid_; }
  /// @return every valid return of the last call (in and out of the grid), in beam order.
  const std::vector<ScanPoint>& points() const { return points_; }
  /// @return number of returns of the last call that fell in the grid.
  std::size_t inGridCount() const { return in_grid_count_; }
  /// @return cos / sin of each beam angle of the last scan (laser frame).
  const std::vector<float>& beamCos() const { return beams_.cos(); }
  const std::vector<float>& beamSin() const { return beams_.sin(); }

  const GridConfig& config() const { return config_; }
  int rows() const { return grid_.rows; }
  int cols() const { return grid_.cols; }

  /// @brief Reference-frame x (m) of the centre of column col.
  double cellCentreX(double col) const { return config_.x_min + (col + 0.5) * config_.cell_size; }
  /// @brief Reference-frame y (m) of the centre of row row.
  double cellCentreY(double row) const { return config_.y_max - (row + 0.5) * config_.cell_size; }

private:
  GridConfig config_;
  cv::Mat grid_;
  std::vector<ScanPoint> points_;
  BeamTable beams_;
  std::size_t in_grid_count_ = 0;
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_SCAN_RASTERIZER_H
