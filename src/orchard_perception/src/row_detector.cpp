/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/row_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "orchard_perception/config_check.h"

namespace orchard_perception
{
constexpr double RowEstimateResult::kNaN;
constexpr double RowEstimateResult::kInf;

std::string RowDetectorConfig::validate() const
{
  return ConfigCheck()
      .then(finder.validate())
      .then(refine.validate())
      .then(RowWidthConfig::validate())
      .greater("max_parallel_error", max_parallel_error, 0.0)
      .atLeast("min_row_distance", min_row_distance, 0.0)
      .atLeast("support_bin", support_bin, 0.05)
      .atLeast("single_row_min_support", single_row_min_support, 1)
      .atLeast("row_min_extent", row_min_extent, 0.0)
      .atLeast("single_row_min_votes", single_row_min_votes, 2)
      .greater("confidence_votes", confidence_votes, 0.0)
      .atLeast("end_of_row_margin", end_of_row_margin, 0.0)
      .then(CorridorConfig::validate())
      .then(ConsistencyGateConfig::validate())
      .error();
}

namespace
{
// The direction of a pair's centreline: halfway between its two row lines,
// on the left line's branch.
double pairHeading(const Line& left, const Line& right)
{
  return wrapLineAngle(left.angle + 0.5 * wrapLineAngle(right.angle - left.angle));
}

const std::vector<Line> kNoLines;
// m, returns closer than this along a row belong to one tree.
constexpr float kTreeGap = 0.3f;
}  // namespace

RowDetector::RowDetector(const RowDetectorConfig& config)
  : config_(validated(config, "RowDetectorConfig"))
  , finder_(config.finder)
  , width_(config)
  , gate_(config)
  , corridor_(config)
  , candidates_(&kNoLines)
{
  scratch_.reserve(2048);
  support_.reserve(static_cast<std::size_t>(config_.finder.max_lines));
  result_.failure.reserve(64);
  reset();
}

void RowDetector::reset()
{
  width_.reset();
  gate_.reset();
  side_rms_[0] = side_rms_[1] = 0.0;
}

const RowEstimateResult& RowDetector::detect(const ScanView& scan, const Pose2D& laser_in_ref)
{
  return detect(scan, laser_in_ref, RowEstimateResult::kNaN);
}

const RowEstimateResult& RowDetector::detect(const ScanView& scan, const Pose2D& laser_in_ref, double stamp)
{
  clearResult();
  detectLane(scan, laser_in_ref, stamp);
  if (!result_.valid && rasterized_)
    searchOwnWay(scan, laser_in_ref);
  return result_;
}

void RowDetector::searchOwnWay(const ScanView& scan, const Pose2D& laser_in_ref)
{
  const CorridorConfig& k = corridor_.config();
  if (!(k.vehicle_half_width > 0.0))
    return;
  // The reference frame's x axis, as wide as the vehicle's body (search()
  // takes corridor_margin off a row width): driven straight, the body meets
  // what stands there; a margin more would take in the canopies of a lane
  // hardly wider than the vehicle.
  Line axis;
  axis.angle = 0.0;
  axis.offset = 0.0;
  const double width = 2.0 * (k.vehicle_half_width + k.corridor_margin);
  const CorridorResult c = corridor_.search(axis, width, scan, laser_in_ref, finder_.rasterizer());
  if (std::isfinite(c.nearest_obstacle))
    result_.obstacle_distance = c.nearest_obstacle;
  if (c.unknown_beams > 0)
    result_.unknown_distance = c.unknown_distance;
}

const RowEstimateResult& RowDetector::detectLane(const ScanView& scan, const Pose2D& laser_in_ref, double stamp)
{
  // Rasterise and Hough.
  if (!findCandidates(scan, laser_in_ref))
    return result_;
  // How far along the lane each candidate's returns spread.
  computeSupport();
  // Checked against the last accepted estimate, when it is recent.
  gate_.open(stamp);
  width_spans_a_row_ = false;
  // The pair, or else a single row.
  const Choice c = choose();
  if (c.held)
    return hold();
  if (c.left >= 0)
    return takePair(c, scan, laser_in_ref, stamp);
  if (pair_rejected_)
    width_.pairsRejected();
  const int single = c.single >= 0 ? c.single : chooseSingle(gate_.active());
  if (width_spans_a_row_)
  {
    // A learned width no lane can have: the next pair is taken as it is. Only
    // now, after this scan's choice, so that no pair of it goes unjudged.
    width_.forget();
    if (single < 0)
    {
      result_.failure.assign("the learned row width spans a seen row: learning it afresh");
      return result_;
    }
  }
  if (single < 0)
  {
    result_.failure.assign("no row line with enough votes");
    return result_;
  }
  if (!width_.known())
  {
    result_.failure.assign("one row seen and no row width known");
    return result_;
  }
  return takeSingle(single, scan, laser_in_ref, stamp);
}

void RowDetector::clearResult()
{
  RowEstimateResult& r = result_;
  r.valid = r.left_valid = r.right_valid = false;
  r.lateral_error = r.heading_error = RowEstimateResult::kNaN;
  r.left_distance = r.right_distance = r.left_angle = r.right_angle = RowEstimateResult::kNaN;
  r.row_width = RowEstimateResult::kNaN;
  r.confidence = 0.0;
  r.end_of_row_distance = RowEstimateResult::kNaN;
  // Without the rows the corridor is unknown: NaN (not +Inf, "clear"), so a
  // consumer keeps the obstacle it saw last instead of forgetting it.
  r.obstacle_distance = RowEstimateResult::kNaN;
  r.unknown_distance = RowEstimateResult::kNaN;
  r.unknown_beams = 0;
  r.left_line = r.right_line = r.centre_line = Line();
  r.failure.clear();
  candidates_ = &kNoLines;
  rasterized_ = false;
}

bool RowDetector::findCandidates(const ScanView& scan, const Pose2D& laser_in_ref)
{
  RowEstimateResult& r = result_;
  if (scan.ranges == nullptr || scan.count == 0)
  {
    r.failure.assign("empty scan");
    return false;
  }
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0)
  {
    r.failure.assign("bad scan angles");
    return false;
  }
  if (!std::isfinite(laser_in_ref.x) || !std::isfinite(laser_in_ref.y) || !std::isfinite(laser_in_ref.yaw))
  {
    r.failure.assign("bad laser pose");
    return false;
  }
  candidates_ = &finder_.findLines(scan, laser_in_ref);
  rasterized_ = true;
  const ScanRasterizer& ras = finder_.rasterizer();
  if (ras.points().empty())
    r.failure.assign("no valid returns");
  else if (ras.inGridCount() < static_cast<std::size_t>(config_.finder.threshold))
    r.failure.assign("too few returns in the grid");
  else if (candidates_->empty())
    r.failure.assign("no line found");
  return r.failure.empty();
}

void RowDetector::computeSupport()
{
  // Support = how many support_bin stretches along the line hold a return near
  // it: a row of trees covers many, a line through one dense blob (a near
  // canopy, a bush) only a few, however many votes it has.
  const std::vector<Line>& c = *candidates_;
  const std::vector<ScanPoint>& pts = finder_.rasterizer().points();
  const double gate = 0.5 * config_.refine.initial_gate;
  const double inv_bin = 1.0 / config_.support_bin;
  support_.assign(c.size(), 0);
  extent_.assign(c.size(), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    std::uint64_t bits[4] = { 0, 0, 0, 0 };
    double t_min = RowEstimateResult::kInf;
    double t_max = -RowEstimateResult::kInf;
    const float ca = static_cast<float>(std::cos(c[i].angle));
    const float sa = static_cast<float>(std::sin(c[i].angle));
    const float off = static_cast<float>(c[i].offset);
    const float g = static_cast<float>(gate);
    for (const ScanPoint& p : pts)
    {
      if (!p.in_grid || std::fabs(-sa * p.x + ca * p.y - off) > g)
        continue;
      const double t = ca * p.x + sa * p.y;
      const int b = static_cast<int>(std::floor(t * inv_bin)) + 64;
      if (b < 0 || b >= 256)
        continue;
      bits[b >> 6] |= std::uint64_t(1) << (b & 63);
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
    }
    int n = 0;
    for (std::uint64_t w : bits)
      n += __builtin_popcountll(w);
    support_[i] = n;
    extent_[i] = n > 0 ? t_max - t_min : 0.0;
  }
}

bool RowDetector::rowLike(std::size_t i) const
{
  // Three bins are the fewest that say more than any line through two points.
  return support_[i] >= config_.single_row_min_support || (support_[i] >= 3 && extent_[i] >= config_.row_min_extent);
}

RowDetector::Choice RowDetector::choose()
{
  Choice c;
  if (choosePair(&c.left, &c.right, gate_.active()) || !gate_.active())
    return c;
  c.single = chooseSingle(true);
  if (c.single >= 0)
    return c;
  // Only lines inconsistent with the recent estimate: a lone outlier (a line
  // through canopy or a gap) is dropped; a change that persists for
  // consistency_reject_limit scans is real and accepted.
  int left = -1;
  int right = -1;
  const bool any_pair = choosePair(&left, &right, false);
  if (!any_pair && chooseSingle(false) < 0)
    return c;
  if (gate_.holdOutlier())
  {
    c.held = true;
    return c;
  }
  gate_.pass();
  c.left = left;
  c.right = right;
  return c;
}

bool RowDetector::choosePair(int* left, int* right, bool gated)
{
  pair_rejected_ = false;
  const std::vector<Line>& c = *candidates_;
  double best = 0.0;
  *left = *right = -1;
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    // Each row of a pair must be a row on its own: spread along the lane.
    if (c[i].offset < config_.min_row_distance || !rowLike(i))
      continue;
    for (std::size_t j = 0; j < c.size(); ++j)
    {
      if (c[j].offset > -config_.min_row_distance || !rowLike(j))
        continue;
      if (std::fabs(wrapLineAngle(c[i].angle - c[j].angle)) > config_.max_parallel_error)
        continue;
      const double w = c[i].offset - c[j].offset;
      if (w < config_.min_row_width || w > config_.max_row_width)
        continue;
      // A lane is bounded by its nearest rows: a pair with a row between
      // them spans two lanes, whatever width was learned (after a headland
      // turn the learned width may be two lanes').
      if (rowBetween(i, j))
        continue;
      double weight = 1.0;
      if (!width_.pairWeight(w, &weight))
      {
        pair_rejected_ = true;
        continue;
      }
      const double score = (support_[i] + support_[j]) * weight;
      if (gated && !gate_.consistent(0.5 * (c[i].offset + c[j].offset), pairHeading(c[i], c[j])))
        continue;
      if (score > best)
      {
        best = score;
        *left = static_cast<int>(i);
        *right = static_cast<int>(j);
      }
    }
  }
  return *left >= 0;
}

bool RowDetector::rowBetween(std::size_t left, std::size_t right) const
{
  const std::vector<Line>& c = *candidates_;
  for (std::size_t k = 0; k < c.size(); ++k)
  {
    // at least as well supported as the pair's weaker row
    if (k == left || k == right || support_[k] < std::min(support_[left], support_[right]) ||
        c[k].votes < config_.single_row_min_votes)
      continue;
    // Along the pair's direction, twice as loosely as a pair's own rows: a
    // spurious pair through trees of several rows is itself askew.
    if (std::fabs(wrapLineAngle(c[k].angle - pairHeading(c[left], c[right]))) > 2.0 * config_.max_parallel_error)
      continue;
    // a lane of at least min_row_width on either side of it
    if (c[k].offset - c[right].offset >= config_.min_row_width && c[left].offset - c[k].offset >= config_.min_row_width)
      return true;
  }
  return false;
}

int RowDetector::chooseSingle(bool gated)
{
  const std::vector<Line>& c = *candidates_;
  // The best-supported line far enough from the vehicle.
  int best = -1;
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    if (std::fabs(c[i].offset) >= config_.min_row_distance && c[i].votes >= config_.single_row_min_votes &&
        rowLike(i) && (best < 0 || support_[i] > support_[static_cast<std::size_t>(best)]))
    {
      if (gated && !(width_.known() && gate_.consistent(width_.centreOffset(c[i].offset), c[i].angle)))
        continue;
      // A width learned over two lanes (on a headland) would place the
      // centreline on the row between them and agree with itself scan after
      // scan: the lone row is not used, and the width, which no lane can
      // have, is learned afresh from the next pair (detectLane).
      if (width_.known() && rowInInferredLane(i))
      {
        width_spans_a_row_ = true;
        continue;
      }
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool RowDetector::rowInInferredLane(std::size_t row) const
{
  const std::vector<Line>& c = *candidates_;
  const double near = c[row].offset;
  const double far = near > 0.0 ? near - width_.width() : near + width_.width();
  const double lo = std::min(near, far) + config_.min_row_width;
  const double hi = std::max(near, far) - config_.min_row_width;
  for (std::size_t k = 0; k < c.size(); ++k)
  {
    // half the lone row's support at least: a weed line through the lane is no row
    if (k == row || c[k].offset < lo || c[k].offset > hi || 2 * support_[k] < support_[row] ||
        c[k].votes < config_.single_row_min_votes || !rowLike(k) ||
        std::fabs(wrapLineAngle(c[k].angle - c[row].angle)) > 2.0 * config_.max_parallel_error)
      continue;
    return true;
  }
  return false;
}

const RowEstimateResult& RowDetector::hold()
{
  result_.failure.assign("row lines inconsistent with the previous estimate");
  return result_;
}

const RowEstimateResult& RowDetector::takePair(const Choice& c, const ScanView& scan, const Pose2D& laser_in_ref,
                                               double stamp)
{
  const std::vector<ScanPoint>& pts = finder_.rasterizer().points();
  const Line& cl = (*candidates_)[static_cast<std::size_t>(c.left)];
  const Line& cr = (*candidates_)[static_cast<std::size_t>(c.right)];
  Line fl = refineLine(pts, cl, config_.refine, &scratch_);
  Line fr = refineLine(pts, cr, config_.refine, &scratch_);
  double w = fl.offset - fr.offset;
  // A refinement that breaks the pair's geometry is not trusted.
  if (std::fabs(wrapLineAngle(fl.angle - fr.angle)) > config_.max_parallel_error || w < config_.min_row_width ||
      w > config_.max_row_width)
  {
    fl = cl;
    fr = cr;
    w = fl.offset - fr.offset;
  }
  // The refinement may still carry a consistent candidate off to other
  // returns (weeds or canopy beside a row): the refined centreline is checked too.
  if (gate_.active() && !gate_.consistent(0.5 * (fl.offset + fr.offset), pairHeading(fl, fr)) && gate_.holdOutlier())
    return hold();
  RowEstimateResult& r = result_;
  r.left_valid = r.right_valid = true;
  r.left_line = fl;
  r.right_line = fr;
  side_rms_[0] = fl.rms;
  side_rms_[1] = fr.rms;
  r.row_width = w;
  r.confidence = width_.addPair(w);
  finish(scan, laser_in_ref, stamp);
  return r;
}

const RowEstimateResult& RowDetector::takeSingle(int single, const ScanView& scan, const Pose2D& laser_in_ref,
                                                 double stamp)
{
  const Line fl = refineLine(finder_.rasterizer().points(), (*candidates_)[static_cast<std::size_t>(single)],
                             config_.refine, &scratch_);
  if (gate_.active() && !gate_.consistent(width_.centreOffset(fl.offset), fl.angle) && gate_.holdOutlier())
    return hold();
  RowEstimateResult& r = result_;
  if (fl.offset > 0.0)
  {
    r.left_valid = true;
    r.left_line = fl;
    side_rms_[0] = fl.rms;
  }
  else
  {
    r.right_valid = true;
    r.right_line = fl;
    side_rms_[1] = fl.rms;
  }
  r.row_width = width_.width();
  finish(scan, laser_in_ref, stamp);
  return r;
}

void RowDetector::finish(const ScanView& scan, const Pose2D& laser_in_ref, double stamp)
{
  RowEstimateResult& r = result_;
  laneErrors();
  endOfRow(scan, laser_in_ref);
  // With one row seen, the other is its parallel a row width away, its
  // returns (wide crowns) as scattered about that line as when it was last
  // fitted, or as the seen row's (the two rows of a lane are alike): the
  // corridor keeps as far inside it as inside a fitted one. The body's own
  // width stays watched whatever the margins (CorridorObstacleFinder).
  Line left = r.left_line;
  Line right = r.right_line;
  if (!r.left_valid)
  {
    left = right;
    left.offset = right.offset + r.row_width;
    left.rms = std::max(side_rms_[0], right.rms);
  }
  else if (!r.right_valid)
  {
    right = left;
    right.offset = left.offset - r.row_width;
    right.rms = std::max(side_rms_[1], left.rms);
  }
  const CorridorResult c =
      corridor_.search(r.centre_line, r.row_width, scan, laser_in_ref, finder_.rasterizer(), &left, &right);
  r.obstacle_distance = c.obstacle_distance;
  r.unknown_distance = c.unknown_distance;
  r.unknown_beams = c.unknown_beams;
  r.valid = true;
  r.failure.clear();
  gate_.accept(r.lateral_error, r.heading_error, r.confidence, stamp);
}

void RowDetector::laneErrors()
{
  RowEstimateResult& r = result_;
  const double v = config_.confidence_votes;
  if (r.left_valid && r.right_valid)
  {
    const double wl = std::max(1, r.left_line.inliers);
    const double wr = std::max(1, r.right_line.inliers);
    // Average the two directions on the same branch before weighting.
    const double diff = wrapLineAngle(r.right_line.angle - r.left_line.angle);
    r.heading_error = wrapLineAngle(r.left_line.angle + diff * wr / (wl + wr));
    r.lateral_error = 0.5 * (r.left_line.offset + r.right_line.offset);
    r.confidence *= 0.5 * (std::min(1.0, r.left_line.votes / v) + std::min(1.0, r.right_line.votes / v));
  }
  else
  {
    // One row: the centreline from the learned width.
    const Line& l = r.left_valid ? r.left_line : r.right_line;
    r.heading_error = l.angle;
    r.lateral_error = width_.centreOffset(l.offset);
    r.confidence = 0.5 * std::min(1.0, l.votes / v);
  }
  r.centre_line.angle = r.heading_error;
  r.centre_line.offset = r.lateral_error;
  r.centre_line.votes = 0;
  if (r.left_valid)
  {
    r.left_distance = r.left_line.offset;
    r.left_angle = r.left_line.angle;
  }
  if (r.right_valid)
  {
    r.right_distance = -r.right_line.offset;
    r.right_angle = r.right_line.angle;
  }
}

void RowDetector::endOfRow(const ScanView& scan, const Pose2D& laser_in_ref)
{
  // The farthest inlier of the seen rows, unless a row runs on to the edge of the view.
  RowEstimateResult& r = result_;
  const double gate = config_.refine.initial_gate;
  const std::vector<ScanPoint>& pts = finder_.rasterizer().points();
  bool ended = true;
  double last = -RowEstimateResult::kInf;
  for (int side = 0; side < 2; ++side)
  {
    const bool seen = side == 0 ? r.left_valid : r.right_valid;
    if (!seen)
      continue;
    const Line& l = side == 0 ? r.left_line : r.right_line;
    const LineExtent e = lineExtent(pts, l, gate);
    if (!(e.along_max >= e.along_min))
      continue;
    last = std::max(last, e.along_max);
    // A row of trees far apart has not ended while its next tree may stand
    // just beyond the view: the margin is at least 1.2 of its tree spacing.
    const double margin = std::max(config_.end_of_row_margin, 1.2 * treeSpacing(pts, l, gate));
    if (e.along_max >= viewEnd(l, scan, laser_in_ref) - margin)
      ended = false;
  }
  r.end_of_row_distance = ended && std::isfinite(last) ? std::max(0.0, last) : RowEstimateResult::kInf;
}

double RowDetector::treeSpacing(const std::vector<ScanPoint>& pts, const Line& l, double gate)
{
  // Along-line places of the row's returns, grouped into trees (returns
  // closer than kTreeGap to the previous one); the spacing is the median
  // distance between the centres of consecutive trees (m), 0 with one tree.
  std::vector<float>& t = scratch_;
  t.clear();
  for (const ScanPoint& p : pts)
    if (p.in_grid && std::fabs(signedDistance(l, p.x, p.y)) <= gate)
      t.push_back(static_cast<float>(alongLine(l, p.x, p.y)));
  std::sort(t.begin(), t.end());
  // centres of the trees, written over the front of t (never ahead of the reading)
  std::size_t trees = 0;
  std::size_t first = 0;
  for (std::size_t i = 1; i <= t.size(); ++i)
  {
    if (i < t.size() && t[i] - t[i - 1] <= kTreeGap)
      continue;
    float sum = 0.0f;
    for (std::size_t k = first; k < i; ++k)
      sum += t[k];
    const float centre = sum / static_cast<float>(i - first);
    t[trees++] = centre;
    first = i;
  }
  std::size_t n = 0;
  for (std::size_t i = 1; i < trees; ++i)
    t[n++] = t[i] - t[i - 1];
  if (n == 0)
    return 0.0;
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   t.begin() + static_cast<std::ptrdiff_t>(n));
  return t[n / 2];
}

double RowDetector::viewEnd(const Line& l, const ScanView& scan, const Pose2D& laser_in_ref) const
{
  const GridConfig& g = config_.finder.grid;
  const double dx = std::cos(l.angle);
  const double dy = std::sin(l.angle);
  const double fx = -dy * l.offset;
  const double fy = dx * l.offset;
  double t = RowEstimateResult::kInf;
  if (dx > 1e-9)
    t = std::min(t, (g.x_max - fx) / dx);
  if (dy > 1e-9)
    t = std::min(t, (g.y_max - fy) / dy);
  else if (dy < -1e-9)
    t = std::min(t, (g.y_min - fy) / dy);
  if (std::isfinite(scan.range_max) && scan.range_max > 0.0)
  {
    // Where the line leaves the scanner's range circle.
    const double qx = fx - laser_in_ref.x;
    const double qy = fy - laser_in_ref.y;
    const double b = qx * dx + qy * dy;
    const double disc = b * b - (qx * qx + qy * qy) + scan.range_max * scan.range_max;
    if (disc >= 0.0)
      t = std::min(t, -b + std::sqrt(disc));
  }
  // Where a tilted scan plane comes down to the ground (its horizon).
  const double g0 = scan.ground_c + scan.ground_cx * fx + scan.ground_cy * fy;
  const double gd = scan.ground_cx * dx + scan.ground_cy * dy;
  if (gd < 0.0 && g0 > 0.0)
    t = std::min(t, -g0 / gd);
  else if (g0 <= 0.0 && gd <= 0.0)
    t = std::min(t, 0.0);  // under the horizon from its foot on: nothing along it is seen
  return t;
}

}  // namespace orchard_perception
