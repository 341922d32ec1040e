/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_ROW_DETECTOR_H
#define ORCHARD_PERCEPTION_ROW_DETECTOR_H

#include <limits>
#include <string>
#include <vector>

#include "orchard_perception/consistency_gate.h"
#include "orchard_perception/corridor_obstacle_finder.h"
#include "orchard_perception/line_finder.h"
#include "orchard_perception/line_geometry.h"
#include "orchard_perception/row_width_tracker.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
/**
 * @brief Parameters of the row detector (see README for the ROS parameter
 * names). The parts' parameters are inherited from their own configurations,
 * so every field keeps its name: RowWidthConfig (expected_row_width,
 * min_row_width, max_row_width, row_width_tolerance, row_width_alpha,
 * relearn_after), CorridorConfig (corridor_margin, corridor_margin_rms, obstacle_min_points,
 * obstacle_cluster_radius, obstacle_min_width, unknown_min_depth) and
 * ConsistencyGateConfig (consistency_*).
 */
struct RowDetectorConfig : RowWidthConfig, CorridorConfig, ConsistencyGateConfig
{
  /// Hough search; direction is the travel direction (0) and direction_range
  /// the largest heading error searched (rad).
  LineFinderConfig finder;
  /// Least-squares refinement of the chosen row lines.
  RefineConfig refine;

  double max_parallel_error = 0.1;  ///< rad, largest angle between the two row lines of a pair
  double min_row_distance = 0.3;    ///< m, a row line must pass at least this far from the reference point
  int single_row_min_votes = 8;     ///< votes a lone row needs to give an estimate
  double support_bin = 0.5;         ///< m, along-line bin of the support count used to rank lines
  int single_row_min_support = 4;   ///< support bins a row needs (alone or in a pair) ...
  /// m, ... or 3 bins whose returns spread at least this far along it: a row
  /// of trees 3 m apart shows only 3 of them in view, while a line along one
  /// crown (a canopy up to 1 m in radius, a bush) spreads less.
  double row_min_extent = 2.5;
  double confidence_votes = 25.0;  ///< votes at which one row counts as fully supported
  double end_of_row_margin = 1.5;  ///< m, rows whose last inlier is this far short of the view end have ended

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief Everything the detector knows about one scan; the fields of
 * orchard_msgs/RowEstimate plus diagnostics. Frame: the reference frame.
 */
struct RowEstimateResult
{
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool valid = false;                 ///< a centreline was found
  bool left_valid = false;            ///< the left (+y) row was seen
  bool right_valid = false;           ///< the right (-y) row was seen
  double lateral_error = kNaN;        ///< m, (r_L - r_R) / 2: signed perpendicular offset of the centreline, + left
  double heading_error = kNaN;        ///< rad, row direction in (-pi/2, pi/2], + rows turn left
  double left_distance = kNaN;        ///< m, r_L >= 0
  double right_distance = kNaN;       ///< m, r_R >= 0
  double left_angle = kNaN;           ///< rad
  double right_angle = kNaN;          ///< rad
  double row_width = kNaN;            ///< m, measured, or the learned value with one row
  double confidence = 0.0;            ///< 0..1
  double end_of_row_distance = kNaN;  ///< m along the lane; +Inf when the rows go on past the view
  /// m along the lane to the nearest obstacle; +Inf when clear; NaN when
  /// invalid, or, with valid true, when the corridor cannot be seen (see unknown_distance).
  /// Invalid with a vehicle configured: finite when an obstacle stands on
  /// the vehicle's own way straight ahead (along the reference x axis), else NaN.
  double obstacle_distance = kNaN;
  /// m along the lane to where the unreadable stretch of the corridor begins
  /// (the nearest point of the unreadable rays inside it); +Inf when the
  /// corridor is readable, NaN when invalid.
  double unknown_distance = kNaN;
  int unknown_beams = 0;  ///< unreadable beams that made the corridor unknown (0 when readable)
  std::string failure;    ///< empty when valid, else why not

  Line left_line;    ///< the left row line (when left_valid)
  Line right_line;   ///< the right row line (when right_valid)
  Line centre_line;  ///< the target course (when valid)
};

/**
 * @brief Finds the two tree rows of an orchard lane in a scan.
 *
 * detect() runs these steps: rasterise and Hough (LineFinder: grid or the
 * paper's polar form, within the heading range, non-maximum suppression);
 * the support of each candidate line (how far along the lane its returns
 * spread); the temporal consistency gate (ConsistencyGate); the choice of the
 * left/right pair that is parallel and agrees with the learned row width
 * (RowWidthTracker), or else of a single row; robust least-squares refinement;
 * then the lane's errors, width and confidence, the end of row, and the
 * corridor ahead (CorridorObstacleFinder: nearest obstacle, or that
 * unreadable beams hide it). The row width learned while both rows are seen
 * gives the centreline from one row.
 * Not thread-safe; one instance per scan stream. Once its buffers have
 * grown, detect() allocates nothing itself: with the polar Hough nothing at
 * all, with the grid Hough only what cv::HoughLines allocates inside the line
 * finder (see LineFinder).
 */
class RowDetector
{
public:
  /// @param config must pass RowDetectorConfig::validate() (throws std::invalid_argument).
  explicit RowDetector(const RowDetectorConfig& config = RowDetectorConfig());

  /**
   * @brief Processes one scan. Never throws on bad data: invalid input gives valid = false.
   * @param scan ranges and beam geometry in the laser frame.
   * @param laser_in_ref pose of the laser in the reference frame (m, rad).
   * @return the estimate, valid until the next call.
   */
  const RowEstimateResult& detect(const ScanView& scan, const Pose2D& laser_in_ref);

  /**
   * @brief As detect(scan, laser_in_ref), with the scan's time for the temporal
   * consistency check against the previous accepted estimate.
   * @param stamp s, any monotonic clock; NaN: no temporal check for this scan.
   */
  const RowEstimateResult& detect(const ScanView& scan, const Pose2D& laser_in_ref, double stamp);

  /// @brief Forgets the learned row width (back to expected_row_width) and the previous estimate.
  void reset();

  /// @return the learned row width (m), NaN when none is known.
  double learnedRowWidth() const { return width_.known() ? width_.width() : RowEstimateResult::kNaN; }
  /// @return Hough candidates of the last scan (reference frame, most votes first, unrefined).
  const std::vector<Line>& candidates() const { return *candidates_; }
  /// @return the line finder (grid and points of the last scan).
  const LineFinder& lineFinder() const { return finder_; }
  /// @return the configuration in use.
  const RowDetectorConfig& config() const { return config_; }

private:
  // Candidate indices chosen for one scan (-1: none).
  struct Choice
  {
    int left = -1;
    int right = -1;
    int single = -1;
    bool held = false;  // only inconsistent lines: this scan is held back
  };

  void clearResult();
  // The lane's steps of detect(): result_ valid or with its failure.
  const RowEstimateResult& detectLane(const ScanView& scan, const Pose2D& laser_in_ref, double stamp);
  // Without a lane: an obstacle on the vehicle's own way straight ahead.
  void searchOwnWay(const ScanView& scan, const Pose2D& laser_in_ref);
  bool findCandidates(const ScanView& scan, const Pose2D& laser_in_ref);
  void computeSupport();
  Choice choose();
  bool choosePair(int* left, int* right, bool gated);
  /** True when a candidate at least as well supported as the pair's weaker
   *  row, along the pair's direction (within
   *  2 max_parallel_error, rad) lies between the left and right candidates
   *  with at least min_row_width (m) to each. */
  bool rowBetween(std::size_t left, std::size_t right) const;
  // Candidate i's returns look like a row: enough bins, spread far enough.
  bool rowLike(std::size_t i) const;
  // m, median space between the trees of the row along l (0: one tree or none).
  double treeSpacing(const std::vector<ScanPoint>& pts, const Line& l, double gate);
  int chooseSingle(bool gated);  // sets width_spans_a_row_ when it passes over a row for rowInInferredLane
  /** True when the lane inferred from candidate row (the row and the learned
   *  width, m) holds another row: a row-like candidate with single_row_min_votes
   *  and at least half the row's support, along the row (within
   *  2 max_parallel_error, rad), with at least min_row_width (m) to both of
   *  the lane's rows. The learned width then spans two lanes. */
  bool rowInInferredLane(std::size_t row) const;
  const RowEstimateResult& takePair(const Choice& c, const ScanView& scan, const Pose2D& laser_in_ref, double stamp);
  const RowEstimateResult& takeSingle(int single, const ScanView& scan, const Pose2D& laser_in_ref, double stamp);
  const RowEstimateResult& hold();
  void finish(const ScanView& scan, const Pose2D& laser_in_ref, double stamp);
  void laneErrors();
  void endOfRow(const ScanView& scan, const Pose2D& laser_in_ref);
  double viewEnd(const Line& l, const ScanView& scan, const Pose2D& laser_in_ref) const;

  RowDetectorConfig config_;
  LineFinder finder_;
  RowWidthTracker width_;
  ConsistencyGate gate_;
  CorridorObstacleFinder corridor_;
  RowEstimateResult result_;
  const std::vector<Line>* candidates_;
  std::vector<float> scratch_;
  std::vector<int> support_;        // per candidate: along-line bins holding returns
  std::vector<double> extent_;      // per candidate: m from its first to its last supporting return
  bool rasterized_ = false;         // this scan's returns are in the rasteriser
  bool pair_rejected_ = false;      // the last choosePair() turned down a pair for its width
  bool width_spans_a_row_ = false;  // a lone row this scan was placed by a width whose lane holds a row
  // m, the RMS residual of the left [0] and right [1] row lines when last
  // fitted: with one row in view, the other row's returns scatter about its
  // inferred line as much as they did about its fitted one.
  double side_rms_[2] = { 0.0, 0.0 };
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_ROW_DETECTOR_H
