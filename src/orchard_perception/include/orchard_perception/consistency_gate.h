/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_CONSISTENCY_GATE_H
#define ORCHARD_PERCEPTION_CONSISTENCY_GATE_H

#include <string>

namespace orchard_perception
{
/**
 * @brief Parameters of the temporal consistency gate (part of
 * RowDetectorConfig; the ROS parameters have the same names).
 *
 * A centreline further than consistency_offset + consistency_offset_rate * dt
 * (m) or consistency_angle + consistency_angle_rate * dt (rad) from the
 * reference (the last accepted estimate with confidence at least
 * consistency_min_confidence, dt s old, at most consistency_max_age) is
 * inconsistent. consistency_reject_limit inconsistent scans in a row are a
 * real change; 0 turns the gate off.
 */
struct ConsistencyGateConfig
{
  double consistency_offset = 0.25;      ///< m
  double consistency_angle = 0.07;       ///< rad (4 deg)
  double consistency_offset_rate = 0.5;  ///< m/s
  double consistency_angle_rate = 0.5;   ///< rad/s
  double consistency_max_age = 0.5;      ///< s
  double consistency_min_confidence = 0.25;
  int consistency_reject_limit = 3;  ///< scans

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief Temporal consistency of the lane estimate: checks each scan's
 * candidate centrelines against the last accepted, confident estimate, with
 * an allowance that grows with its age; holds back a lone outlier and accepts
 * a change that persists for consistency_reject_limit scans.
 *
 * Per scan: open() with its stamp, then consistent() on candidates while
 * active(), holdOutlier() when only inconsistent ones exist, pass() when such
 * a change is accepted, accept() with the estimate that was reported.
 * Allocates nothing.
 */
class ConsistencyGate
{
public:
  /// @param config must pass ConsistencyGateConfig::validate() (throws std::invalid_argument).
  explicit ConsistencyGate(const ConsistencyGateConfig& config = ConsistencyGateConfig());

  /// @brief Forgets the reference and the count of inconsistent scans.
  void reset();

  /**
   * @brief Starts a scan: the gate is active when it is on, a reference
   * exists and the scan is 0 to consistency_max_age s younger than it. An
   * older or future reference (a pause, a clock jump) is forgotten.
   * @param stamp s, any monotonic clock; NaN: not checked.
   * @return active().
   */
  bool open(double stamp);

  /// @return true when this scan's candidates are checked against the reference.
  bool active() const { return active_; }

  /// @brief Lets the rest of this scan through unchecked (a persistent change was accepted).
  void pass() { active_ = false; }

  /**
   * @brief Whether a centreline agrees with the reference within this scan's allowance.
   * @param lateral m, the centreline's offset. @param heading rad, its direction.
   * Meaningful only while active().
   */
  bool consistent(double lateral, double heading) const;

  /**
   * @brief Counts a scan with only inconsistent candidates.
   * @return true when it is to be held back (invalid); false when it is the
   *         consistency_reject_limit-th in a row (a real change: take it; the count restarts).
   */
  bool holdOutlier();

  /**
   * @brief Records the estimate reported for this scan; a confident one
   * (confidence >= consistency_min_confidence) becomes the reference.
   * @param lateral m. @param heading rad. @param confidence 0..1.
   * @param stamp s; NaN: no reference is kept.
   */
  void accept(double lateral, double heading, double confidence, double stamp);

  /// @return m and rad, the allowance of the scan last opened (while active()).
  double allowedOffset() const { return offset_; }
  double allowedAngle() const { return angle_; }

  const ConsistencyGateConfig& config() const { return config_; }

private:
  ConsistencyGateConfig config_;
  bool ref_valid_ = false;
  double ref_lateral_ = 0.0;
  double ref_heading_ = 0.0;
  double ref_stamp_ = 0.0;
  bool active_ = false;   // this scan is checked against the reference
  double offset_ = 0.0;   // m, this scan's allowed change
  double angle_ = 0.0;    // rad
  int inconsistent_ = 0;  // inconsistent scans in a row
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_CONSISTENCY_GATE_H
