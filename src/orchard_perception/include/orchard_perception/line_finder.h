/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_LINE_FINDER_H
#define ORCHARD_PERCEPTION_LINE_FINDER_H

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "orchard_perception/line_geometry.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
/// @brief How the Hough votes are cast.
enum class HoughMethod
{
  /// cv::HoughLines on the rasterised grid (one vote per occupied cell).
  Grid,
  /// The paper's eq. (3): each return votes r = d_i cos(phi_i - theta) directly
  /// from its range and beam angle, in the laser frame (one vote per return).
  Polar
};

/// @brief Parses "grid_hough" / "polar_hough". @return false for any other name.
bool parseHoughMethod(const std::string& name, HoughMethod* method);
/// @return "grid_hough" or "polar_hough".
std::string houghMethodName(HoughMethod method);

/**
 * @brief Parameters of the Hough line search.
 */
struct LineFinderConfig
{
  HoughMethod method = HoughMethod::Grid;
  GridConfig grid;                               ///< region of interest and cell size, in the reference frame
  double direction = 0.0;                        ///< rad, expected line direction in the reference frame
  double direction_range = 0.35;                 ///< rad, lines within +-this of direction are searched (<= pi/2: all)
  double theta_resolution = 0.5 * M_PI / 180.0;  ///< rad, Hough angle step
  double rho_resolution = 0.0;                   ///< m, Hough distance step; 0: one cell (grid.cell_size)
  int threshold = 4;                             ///< minimum votes of a line
  double nms_offset = 0.4;                       ///< m, weaker peaks closer than this in offset ...
  double nms_angle = 0.15;                       ///< rad, ... and in angle to a stronger one are suppressed
  int max_lines = 16;                            ///< lines kept after suppression, strongest first

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief Parameters of the least-squares refinement of a Hough line.
 */
struct RefineConfig
{
  double initial_gate = 0.3;      ///< m, points this close to the Hough line seed the fit
  double min_gate = 0.03;         ///< m, the robust gate never shrinks below this
  double gate_sigmas = 4.0;       ///< the gate is this many robust sigmas (1.4826 MAD) of the residuals
  int iterations = 4;             ///< re-gating passes
  int min_inliers = 3;            ///< fewer inliers: the Hough line is kept unrefined
  double max_angle_change = 0.1;  ///< rad, a fit turning further than this is rejected
  /// m, each return is moved this far along its beam before fitting: the mean
  /// depth of a round trunk's visible face behind its centre is pi/4 of the
  /// radius, so pi/4 * trunk radius puts the line on the trunk centres. 0: off.
  double surface_offset = 0.0;
  /// Each return is weighted by range^this in the fit; 1 evens out the
  /// denser sampling of near trunks. 0: equal weights.
  double range_weight_exponent = 0.0;
  /// Runs of consecutive beams on one object (range step < object_gap) count
  /// as one observation in the fit.
  bool object_weighting = false;
  double object_gap = 0.2;  ///< m

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief Robust total-least-squares refinement of a line over scan points.
 *
 * Seeds with the points within initial_gate of coarse (only points with
 * in_grid set), fits the principal axis, then repeatedly re-gates at
 * gate_sigmas robust sigmas of the residuals (MAD), so trunk faces, canopy
 * edges and clutter beside the row do not pull the line.
 *
 * @param points returns in the frame of coarse.
 * @param coarse starting line (rad, m).
 * @param config gates and iterations.
 * @param scratch reusable buffer (no allocation once it has grown).
 * @return the refined line (votes kept, inliers and rms set); coarse with
 *         inliers = 0 when too few points support it.
 */
Line refineLine(const std::vector<ScanPoint>& points, const Line& coarse, const RefineConfig& config,
                std::vector<float>* scratch);

/// @brief Extent of a refined line's inliers along its direction (see alongLine()).
struct LineExtent
{
  double along_min = 0.0;  ///< m
  double along_max = 0.0;  ///< m
};

/**
 * @brief Along-line extent of the points within gate of a line.
 * @param points returns (only in_grid ones are used). @param l line. @param gate m.
 * @return extent; along_min > along_max when no point is within the gate.
 */
LineExtent lineExtent(const std::vector<ScanPoint>& points, const Line& l, double gate);

/**
 * @brief Finds the strongest straight lines in one scan with a Hough transform.
 *
 * This is the public line-fitting core (also usable for a wall in a
 * calibration scan): rasterise, vote, non-maximum suppression, lines in
 * metres/radians in the reference frame. All its buffers are reused: once
 * they have grown, findLines() allocates nothing with HoughMethod::Polar, and
 * with HoughMethod::Grid only what cv::HoughLines allocates inside each call
 * (its accumulator, angle tables and peak list: about ten blocks a call on
 * OpenCV 4.6, two calls when the heading range wraps past the image angle 0).
 */
class LineFinder
{
public:
  /// @param config must pass LineFinderConfig::validate() (throws std::invalid_argument).
  explicit LineFinder(const LineFinderConfig& config = LineFinderConfig());

  /**
   * @brief Runs the Hough transform on one scan.
   * @param scan the scan, in the laser frame.
   * @param laser_in_ref pose of the laser in the reference frame (m, rad).
   * @return up to max_lines lines in the reference frame, most votes first
   *         (votes set, not refined); valid until the next call.
   */
  const std::vector<Line>& findLines(const ScanView& scan, const Pose2D& laser_in_ref);

  /**
   * @brief findLines() followed by refineLine() on each line.
   * @return refined lines, most votes first; valid until the next call.
   */
  const std::vector<Line>& findRefinedLines(const ScanView& scan, const Pose2D& laser_in_ref,
                                            const RefineConfig& refine);

  /// @return the rasteriser holding the last scan's grid and points.
  const ScanRasterizer& rasterizer() const { return rasterizer_; }
  const LineFinderConfig& config() const { return config_; }

private:
  void voteGrid();
  void votePolar(const Pose2D& laser_in_ref);
  void suppress();

  LineFinderConfig config_;
  ScanRasterizer rasterizer_;
  std::vector<cv::Vec3f> cv_lines_;
  std::vector<Line> raw_;
  std::vector<std::uint64_t> order_;  // sort keys of raw_: (0x7fffffff - votes) << 32 | index
  std::vector<Line> lines_;
  std::vector<float> scratch_;
  // Polar accumulator and its angle table, reused between scans.
  std::vector<int> accumulator_;
  std::vector<float> theta_cos_, theta_sin_;
  double polar_yaw_ = 0.0;
  double polar_theta0_ = 0.0;
  int polar_num_theta_ = 0;
  int polar_num_rho_ = 0;
  double polar_rho_max_ = 0.0;
  bool polar_table_valid_ = false;
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_LINE_FINDER_H
