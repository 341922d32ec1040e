/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_ROW_WIDTH_TRACKER_H
#define ORCHARD_PERCEPTION_ROW_WIDTH_TRACKER_H

#include <string>

namespace orchard_perception
{
/**
 * @brief Parameters of the row-width tracker (part of RowDetectorConfig; the
 * ROS parameters have the same names).
 */
struct RowWidthConfig
{
  double expected_row_width = 3.0;   ///< m, prior row width; 0: unknown until both rows are seen
  double min_row_width = 1.5;        ///< m, narrower pairs are never rows
  double max_row_width = 8.0;        ///< m, wider pairs are never rows
  double row_width_tolerance = 0.5;  ///< m, a pair further than this from the learned width is rejected
  double row_width_alpha = 0.1;      ///< weight of a new pair in the learned width (exponential average)
  int relearn_after = 20;            ///< consecutive rejected pairs after which the width is learned afresh

  /// @brief Empty string when usable, else the name of the first bad field and why.
  std::string validate() const;
};

/**
 * @brief The lane's row width: learned from the pairs of rows seen
 * (exponential average), used to weigh and reject candidate pairs, learned
 * afresh after relearn_after scans in a row turned pairs down for their
 * width, and used to infer the centreline from a lone row.
 *
 * The width is "known" (usable for a lone row) from the prior
 * expected_row_width or the first pair, and "measured" once a pair was seen;
 * only a measured width judges new pairs. Allocates nothing.
 */
class RowWidthTracker
{
public:
  /// @param config must pass RowWidthConfig::validate() (throws std::invalid_argument).
  explicit RowWidthTracker(const RowWidthConfig& config = RowWidthConfig());

  /// @brief Back to the prior: expected_row_width (known when > 0), nothing measured.
  void reset();

  /// @return true when a width is available for single-row inference.
  bool known() const { return known_; }
  /// @return true when the width comes from seen pairs (then it judges new pairs).
  bool measured() const { return measured_; }
  /// @return the learned width (m); meaningful only when known().
  double width() const { return width_; }

  /**
   * @brief How well a candidate pair's width agrees with the measured width.
   * @param pair_width m, the distance between the pair's two row lines.
   * @param[out] weight the pair's score factor, exp(-dw^2 / 2) with dw the
   *             difference in units of row_width_tolerance; 1 while nothing is measured.
   * @return false when the pair is rejected (|dw| > 1); *weight is then unset.
   */
  bool pairWeight(double pair_width, double* weight) const;

  /**
   * @brief Takes the width of the pair of rows chosen for this scan into the
   * learned width (the first pair's width is taken as it is).
   * @param pair_width m.
   * @return the pair's width confidence, 0..1: exp(-dw^2 / 2) against the
   *         width learned before it, 1 when none was measured.
   */
  double addPair(double pair_width);

  /**
   * @brief Counts a scan in which no pair was taken and a pair was turned
   * down for its width; after relearn_after such scans in a row the measured
   * width is dropped (the next pair is taken as it is). No effect while nothing is measured.
   */
  void pairsRejected();

  /**
   * @brief Drops the measured width at once (the next pair is taken as it
   * is); still known for a lone row until then. No effect while nothing is measured.
   */
  void forget();

  /**
   * @brief Single-row inference: the centreline's offset from one row line's.
   * @param row_offset m, signed offset of the row line (+ left: the left row).
   * @return m, the row's offset moved half the learned width towards the vehicle's side.
   */
  double centreOffset(double row_offset) const
  {
    return row_offset > 0.0 ? row_offset - 0.5 * width_ : row_offset + 0.5 * width_;
  }

  const RowWidthConfig& config() const { return config_; }

private:
  RowWidthConfig config_;
  double width_ = 0.0;
  bool known_ = false;
  bool measured_ = false;
  int rejected_ = 0;  // scans in a row whose pairs were turned down
};

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_ROW_WIDTH_TRACKER_H
