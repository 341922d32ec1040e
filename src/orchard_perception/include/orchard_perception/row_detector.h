/*
 * Copyright (c) 2026, orchard_nav maintainers. BSD-3-Clause.
 */
#ifndef ORCHARD_PERCEPTION_ROW_DETECTOR_H
#define ORCHARD_PERCEPTION_ROW_DETECTOR_H

#include <limits>
#include <string>
#include <vector>

#include "orchard_perception/line_finder.h"
#include "orchard_perception/line_geometry.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
/**
 * @brief Parameters of the row detector (see README for the ROS parameter names).
 */
struct RowDetectorConfig
{
  /// Hough search; direction is the travel direction (0) and direction_range
  /// the largest heading error searched (rad).
  LineFinderConfig finder;
  /// Least-squares refinement of the chosen row lines.
  RefineConfig refine;

  double expected_row_width = 3.0;  ///< m, prior row width; 0: unknown until both rows are seen
  double min_row_width = 1.5;       ///< m, narrower pairs are never rows
  double max_row_width = 8.0;       ///< m, wider pairs are never rows
  double row_width_tolerance = 0.5; ///< m, a pair further than this from the learned width is rejected
  double row_width_alpha = 0.1;     ///< weight of a new pair in the learned width (exponential average)
  int relearn_after = 20;           ///< consecutive rejected pairs after which the width is learned afresh
  double max_parallel_error = 0.1;  ///< rad, largest angle between the two row lines of a pair
  double min_row_distance = 0.3;    ///< m, a row line must pass at least this far from the reference point
  int single_row_min_votes = 8;     ///< votes a lone row needs to give an estimate
  double support_bin = 0.5;         ///< m, along-line bin of the support count used to rank lines
  int single_row_min_support = 4;   ///< support bins a lone row needs
  double confidence_votes = 25.0;   ///< votes at which one row counts as fully supported
  double end_of_row_margin = 1.5;   ///< m, rows whose last inlier is this far short of the view end have ended
  double corridor_margin = 0.3;     ///< m, the obstacle corridor stays this far inside each row line
  int obstacle_min_points = 2;      ///< returns an obstacle cluster needs at least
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

  /// Temporal consistency (used when detect() is given stamps): a centreline
  /// further than consistency_offset + consistency_offset_rate * dt (m) or
  /// consistency_angle + consistency_angle_rate * dt (rad) from the reference
  /// (the last accepted estimate with confidence at least
  /// consistency_min_confidence, dt s old, at most consistency_max_age) is inconsistent. Consistent candidate
  /// pairs/rows are preferred; when only inconsistent ones exist the scan is
  /// invalid, until consistency_reject_limit scans in a row were (then the new
  /// geometry is accepted). consistency_reject_limit 0 turns the check off.
  double consistency_offset = 0.25;       ///< m
  double consistency_angle = 0.07;        ///< rad (4 deg)
  double consistency_offset_rate = 0.5;   ///< m/s
  double consistency_angle_rate = 0.5;    ///< rad/s
  double consistency_max_age = 0.5;       ///< s
  double consistency_min_confidence = 0.25;
  int consistency_reject_limit = 3;       ///< scans

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief Everything the detector knows about one scan; the fields of
 * orchard_perception/RowEstimate plus diagnostics. Frame: the reference frame.
 */
struct RowEstimateResult
{
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool valid = false;          ///< a centreline was found
  bool left_valid = false;     ///< the left (+y) row was seen
  bool right_valid = false;    ///< the right (-y) row was seen
  double lateral_error = kNaN; ///< m, (r_L - r_R) / 2: signed perpendicular offset of the centreline, + left
  double heading_error = kNaN; ///< rad, row direction in (-pi/2, pi/2], + rows turn left
  double left_distance = kNaN; ///< m, r_L >= 0
  double right_distance = kNaN;///< m, r_R >= 0
  double left_angle = kNaN;    ///< rad
  double right_angle = kNaN;   ///< rad
  double row_width = kNaN;     ///< m, measured, or the learned value with one row
  double confidence = 0.0;     ///< 0..1
  double end_of_row_distance = kNaN;  ///< m along the lane; +Inf when the rows go on past the view
  /// m along the lane to the nearest obstacle; +Inf when clear; NaN when
  /// invalid, or, with valid true, when the corridor cannot be seen (see unknown_distance).
  double obstacle_distance = kNaN;
  /// m along the lane to where the unreadable stretch of the corridor begins
  /// (the nearest point of the unreadable rays inside it); +Inf when the
  /// corridor is readable, NaN when invalid.
  double unknown_distance = kNaN;
  int unknown_beams = 0;       ///< unreadable beams that made the corridor unknown (0 when readable)
  std::string failure;         ///< empty when valid, else why not

  Line left_line;    ///< the left row line (when left_valid)
  Line right_line;   ///< the right row line (when right_valid)
  Line centre_line;  ///< the target course (when valid)
};

/**
 * @brief Finds the two tree rows of an orchard lane in a scan.
 *
 * Rasterise, Hough (grid or the paper's polar form) within the heading
 * range, non-maximum suppression, choice of the left/right pair that is
 * parallel and agrees with the learned row width, robust least-squares
 * refinement of both lines, then the lane's errors, width, confidence, end of
 * row and nearest obstacle (or that unreadable beams hide the corridor). The
 * row width is learned (exponential average) while both rows are seen and
 * used to infer the centreline from one row.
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
  double learnedRowWidth() const { return width_known_ ? learned_width_ : RowEstimateResult::kNaN; }
  /// @return Hough candidates of the last scan (reference frame, most votes first, unrefined).
  const std::vector<Line>& candidates() const { return *candidates_; }
  /// @return the line finder (grid and points of the last scan).
  const LineFinder& lineFinder() const { return finder_; }
  const RowDetectorConfig& config() const { return config_; }

private:
  bool choosePair(int* left, int* right, bool gated);
  int chooseSingle(bool gated) const;
  bool consistent(double lateral, double heading) const;
  void accept(const RowEstimateResult& r, double stamp);
  bool holdOutlier(RowEstimateResult* r);
  void computeSupport();
  void finish(RowEstimateResult* r, const ScanView& scan, const Pose2D& laser_in_ref);
  double viewEnd(const Line& l, const ScanView& scan, const Pose2D& laser_in_ref) const;
  void searchCorridor(RowEstimateResult* r, const ScanView& scan, const Pose2D& laser_in_ref);

  RowDetectorConfig config_;
  LineFinder finder_;
  RowEstimateResult result_;
  const std::vector<Line>* candidates_;
  std::vector<float> scratch_;
  std::vector<int> support_;  // per candidate: along-line bins holding returns
  std::vector<float> corridor_;  // along-lane coordinates of corridor returns
  std::vector<float> corridor_u_;
  std::vector<int> order_;
  double learned_width_ = 0.0;
  bool width_known_ = false;   // a width is available for single-row inference
  bool width_measured_ = false;  // the width comes from seen pairs (gates new pairs)
  int rejected_pairs_ = 0;
  bool pair_rejected_ = false;  // the last choosePair() turned down a pair for its width
  // Previous accepted estimate, the reference of the consistency check.
  bool ref_valid_ = false;
  double ref_lateral_ = 0.0;
  double ref_heading_ = 0.0;
  double ref_stamp_ = 0.0;
  bool gate_active_ = false;  // this scan is checked against the reference
  double gate_offset_ = 0.0;  // m, this scan's allowed change
  double gate_angle_ = 0.0;   // rad
  int inconsistent_ = 0;      // inconsistent scans in a row
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_ROW_DETECTOR_H
