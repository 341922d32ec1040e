/*
 * Copyright (c) 2026, orchard_nav maintainers. BSD-3-Clause.
 */
#include "orchard_perception/row_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace orchard_perception
{
constexpr double RowEstimateResult::kNaN;
constexpr double RowEstimateResult::kInf;

std::string RowDetectorConfig::validate() const
{
  std::string e = finder.validate();
  if (!e.empty())
    return e;
  e = refine.validate();
  if (!e.empty())
    return e;
  if (!std::isfinite(min_row_width) || min_row_width <= 0.0)
    return "min_row_width must be > 0";
  if (!std::isfinite(max_row_width) || max_row_width <= min_row_width)
    return "max_row_width must be > min_row_width";
  if (!std::isfinite(expected_row_width) ||
      (expected_row_width != 0.0 && (expected_row_width < min_row_width || expected_row_width > max_row_width)))
    return "expected_row_width must be 0 or within [min_row_width, max_row_width]";
  if (!std::isfinite(row_width_tolerance) || row_width_tolerance <= 0.0)
    return "row_width_tolerance must be > 0";
  if (!std::isfinite(row_width_alpha) || row_width_alpha <= 0.0 || row_width_alpha > 1.0)
    return "row_width_alpha must be in (0, 1]";
  if (relearn_after < 1)
    return "relearn_after must be >= 1";
  if (!std::isfinite(max_parallel_error) || max_parallel_error <= 0.0)
    return "max_parallel_error must be > 0";
  if (!std::isfinite(min_row_distance) || min_row_distance < 0.0)
    return "min_row_distance must be >= 0";
  if (!std::isfinite(support_bin) || support_bin < 0.05)
    return "support_bin must be >= 0.05";
  if (single_row_min_support < 1)
    return "single_row_min_support must be >= 1";
  if (single_row_min_votes < 2)
    return "single_row_min_votes must be >= 2";
  if (!std::isfinite(confidence_votes) || confidence_votes <= 0.0)
    return "confidence_votes must be > 0";
  if (!std::isfinite(end_of_row_margin) || end_of_row_margin < 0.0)
    return "end_of_row_margin must be >= 0";
  if (!std::isfinite(corridor_margin) || corridor_margin < 0.0)
    return "corridor_margin must be >= 0";
  if (obstacle_min_points < 1)
    return "obstacle_min_points must be >= 1";
  if (!std::isfinite(obstacle_cluster_radius) || obstacle_cluster_radius <= 0.0)
    return "obstacle_cluster_radius must be > 0";
  if (!std::isfinite(obstacle_min_width) || obstacle_min_width < 0.0)
    return "obstacle_min_width must be >= 0";
  if (!std::isfinite(unknown_min_depth) || unknown_min_depth < 0.0)
    return "unknown_min_depth must be >= 0";
  if (!std::isfinite(consistency_offset) || consistency_offset <= 0.0)
    return "consistency_offset must be > 0";
  if (!std::isfinite(consistency_angle) || consistency_angle <= 0.0)
    return "consistency_angle must be > 0";
  if (!std::isfinite(consistency_offset_rate) || consistency_offset_rate < 0.0)
    return "consistency_offset_rate must be >= 0";
  if (!std::isfinite(consistency_angle_rate) || consistency_angle_rate < 0.0)
    return "consistency_angle_rate must be >= 0";
  if (!std::isfinite(consistency_max_age) || consistency_max_age <= 0.0)
    return "consistency_max_age must be > 0";
  if (!std::isfinite(consistency_min_confidence) || consistency_min_confidence < 0.0 ||
      consistency_min_confidence > 1.0)
    return "consistency_min_confidence must be in [0, 1]";
  if (consistency_reject_limit < 0)
    return "consistency_reject_limit must be >= 0";
  return std::string();
}

namespace
{
const RowDetectorConfig& checked(const RowDetectorConfig& c)
{
  const std::string e = c.validate();
  if (!e.empty())
    throw std::invalid_argument("RowDetectorConfig: " + e);
  return c;
}

// The part of the ray (t0 + s at, u0 + s au), s in [0, s_max], in lane
// coordinates (t along the lane, u across it, m) that lies inside the corridor
// t > 0, |u| < half. False when the ray misses the corridor; else *depth is
// the along-lane length of that part (m) and *nearest its smallest t (m).
bool corridorPart(double t0, double u0, double at, double au, double s_max, double half, double* depth,
                  double* nearest)
{
  const double eps = 1e-12;
  double lo = 0.0;
  double hi = s_max;
  if (at > eps)
    lo = std::max(lo, -t0 / at);
  else if (at < -eps)
    hi = std::min(hi, -t0 / at);
  else if (!(t0 > 0.0))
    return false;
  if (std::fabs(au) > eps)
  {
    const double a = (-half - u0) / au;
    const double b = (half - u0) / au;
    lo = std::max(lo, std::min(a, b));
    hi = std::min(hi, std::max(a, b));
  }
  else if (!(std::fabs(u0) < half))
  {
    return false;
  }
  if (!(hi > lo))
    return false;
  *depth = std::fabs(at) * (hi - lo);
  *nearest = std::min(t0 + lo * at, t0 + hi * at);
  return true;
}

// Distance (m) from (ox, oy) along the unit direction (ex, ey) to where the
// ray leaves the grid; 0 when it never is inside it.
double gridExit(const GridConfig& g, double ox, double oy, double ex, double ey)
{
  const double eps = 1e-12;
  double lo = 0.0;
  double hi = RowEstimateResult::kInf;
  const double o[2] = { ox, oy };
  const double e[2] = { ex, ey };
  const double mn[2] = { g.x_min, g.y_min };
  const double mx[2] = { g.x_max, g.y_max };
  for (int k = 0; k < 2; ++k)
  {
    if (std::fabs(e[k]) > eps)
    {
      const double a = (mn[k] - o[k]) / e[k];
      const double b = (mx[k] - o[k]) / e[k];
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    }
    else if (o[k] < mn[k] || o[k] > mx[k])
    {
      return 0.0;
    }
  }
  return hi > lo ? hi : 0.0;
}
}  // namespace

RowDetector::RowDetector(const RowDetectorConfig& config)
  : config_(checked(config)), finder_(config.finder), candidates_(nullptr)
{
  static const std::vector<Line> kNone;
  candidates_ = &kNone;
  scratch_.reserve(2048);
  corridor_.reserve(2048);
  corridor_u_.reserve(2048);
  order_.reserve(2048);
  support_.reserve(static_cast<std::size_t>(config_.finder.max_lines));
  result_.failure.reserve(64);
  reset();
}

void RowDetector::reset()
{
  learned_width_ = config_.expected_row_width;
  width_known_ = config_.expected_row_width > 0.0;
  width_measured_ = false;
  rejected_pairs_ = 0;
  ref_valid_ = false;
  inconsistent_ = 0;
}

void RowDetector::accept(const RowEstimateResult& r, double stamp)
{
  inconsistent_ = 0;
  if (!std::isfinite(stamp))
  {
    ref_valid_ = false;
    return;
  }
  // A weak estimate (a lone row with few votes, a pair off the learned width)
  // is reported but does not become the reference: it would let the next
  // outlier through.
  if (r.confidence < config_.consistency_min_confidence)
    return;
  ref_valid_ = true;
  ref_lateral_ = r.lateral_error;
  ref_heading_ = r.heading_error;
  ref_stamp_ = stamp;
}

bool RowDetector::holdOutlier(RowEstimateResult* r)
{
  if (++inconsistent_ < config_.consistency_reject_limit)
  {
    r->failure.assign("row lines inconsistent with the previous estimate");
    return true;
  }
  // Inconsistent for consistency_reject_limit scans in a row: a real change.
  inconsistent_ = 0;
  return false;
}

bool RowDetector::consistent(double lateral, double heading) const
{
  return std::fabs(lateral - ref_lateral_) <= gate_offset_ &&
         std::fabs(wrapLineAngle(heading - ref_heading_)) <= gate_angle_;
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
    if (c[i].offset < config_.min_row_distance || support_[i] < config_.single_row_min_support)
      continue;
    for (std::size_t j = 0; j < c.size(); ++j)
    {
      if (c[j].offset > -config_.min_row_distance || support_[j] < config_.single_row_min_support)
        continue;
      if (std::fabs(wrapLineAngle(c[i].angle - c[j].angle)) > config_.max_parallel_error)
        continue;
      const double w = c[i].offset - c[j].offset;
      if (w < config_.min_row_width || w > config_.max_row_width)
        continue;
      double score = support_[i] + support_[j];
      if (width_measured_)
      {
        const double dw = (w - learned_width_) / config_.row_width_tolerance;
        if (std::fabs(dw) > 1.0)
        {
          pair_rejected_ = true;
          continue;
        }
        score *= std::exp(-0.5 * dw * dw);
      }
      if (gated)
      {
        const double heading = wrapLineAngle(c[i].angle + 0.5 * wrapLineAngle(c[j].angle - c[i].angle));
        if (!consistent(0.5 * (c[i].offset + c[j].offset), heading))
          continue;
      }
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

int RowDetector::chooseSingle(bool gated) const
{
  const std::vector<Line>& c = *candidates_;
  // The best-supported line far enough from the vehicle.
  int best = -1;
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    if (std::fabs(c[i].offset) >= config_.min_row_distance && c[i].votes >= config_.single_row_min_votes &&
        support_[i] >= config_.single_row_min_support && (best < 0 || support_[i] > support_[static_cast<std::size_t>(best)]))
    {
      if (gated && !(width_known_ && consistent(c[i].offset > 0.0 ? c[i].offset - 0.5 * learned_width_
                                                                  : c[i].offset + 0.5 * learned_width_,
                                                c[i].angle)))
        continue;
      best = static_cast<int>(i);
    }
  }
  return best;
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
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    std::uint64_t bits[4] = { 0, 0, 0, 0 };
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
    }
    int n = 0;
    for (std::uint64_t w : bits)
      n += __builtin_popcountll(w);
    support_[i] = n;
  }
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
  return t;
}

void RowDetector::searchCorridor(RowEstimateResult* r, const ScanView& scan, const Pose2D& laser_in_ref)
{
  r->obstacle_distance = RowEstimateResult::kInf;
  r->unknown_distance = RowEstimateResult::kInf;
  r->unknown_beams = 0;
  const double half = 0.5 * r->row_width - config_.corridor_margin;
  if (!(half > 0.0))
    return;
  // Clusters are runs of corridor returns in consecutive beams (one beam
  // without a return may lie inside, and so may any number of unreadable
  // beams, which can be the object's own surface); a return outside the
  // corridor, a gap of two or more beams without a return that are not all
  // unreadable, or a range jump larger than obstacle_cluster_radius between
  // consecutive returns ends a run. A cluster is an obstacle by its chord
  // across the beams from its first to its last return (its width, not its
  // depth, which range noise inflates), so a weed a few cm wide never is
  // however close it is, while a post or a person is wherever two beams hit it
  // far enough apart.
  //
  // Unreadable beams (NaN, -Inf, below range_min: REP 117 "no measurement" and
  // "too close") may hide anything along their rays. A beam whose ray from the
  // laser to range_max (the grid's edge without one) runs at least
  // unknown_min_depth along the lane inside the corridor looks into it;
  // obstacle_min_points of those in a row make the corridor unknown, unless
  // they lie inside an obstacle cluster (they are then that obstacle). +Inf
  // and ranges beyond range_max are "nothing in range": clear, as before.
  const Line& cl = r->centre_line;
  const double dx = std::cos(cl.angle);
  const double dy = std::sin(cl.angle);
  const double lt = alongLine(cl, laser_in_ref.x, laser_in_ref.y);
  const double lu = signedDistance(cl, laser_in_ref.x, laser_in_ref.y);
  const double cy = std::cos(laser_in_ref.yaw);
  const double sy = std::sin(laser_in_ref.yaw);
  const bool range_limited = std::isfinite(scan.range_max) && scan.range_max > 0.0;
  // The same limit as the rasteriser's: below it a value is not a return.
  const float rmin = static_cast<float>(std::isfinite(scan.range_min) ? scan.range_min : 0.0);
  const ScanRasterizer& ras = finder_.rasterizer();
  const std::vector<ScanPoint>& pts = ras.points();
  const std::vector<float>& bc = ras.beamCos();
  const std::vector<float>& bs = ras.beamSin();
  const double inc = std::fabs(scan.angle_increment);
  const int min_points = config_.obstacle_min_points;

  double nearest = RowEstimateResult::kInf;
  int unknown = 0;
  double unknown_near = RowEstimateResult::kInf;
  // The open cluster, and the unknown runs bridged into it.
  const ScanPoint* first = nullptr;
  const ScanPoint* prev = nullptr;
  int n = 0;
  double near_t = RowEstimateResult::kInf;
  int held = 0;
  double held_near = RowEstimateResult::kInf;
  // The beams since the last return: how many, whether all are unreadable,
  // and the unknown runs among them.
  int gap = 0;
  bool gap_unreadable = true;
  int gap_unknown = 0;
  double gap_near = RowEstimateResult::kInf;
  // The current run of unreadable beams that look into the corridor.
  int run = 0;
  double run_near = RowEstimateResult::kInf;

  auto endRun = [&]() {
    if (run >= min_points)
    {
      gap_unknown += run;
      gap_near = std::min(gap_near, run_near);
    }
    run = 0;
    run_near = RowEstimateResult::kInf;
  };
  auto commit = [&](int beams, double near) {
    if (beams <= 0)
      return;
    unknown += beams;
    unknown_near = std::min(unknown_near, near);
  };
  auto close = [&]() {
    bool obstacle = false;
    if (first != nullptr && n >= min_points)
    {
      const double span = inc * static_cast<double>(prev->beam - first->beam);
      const double chord = (first->range + prev->range) * std::sin(0.5 * span);
      obstacle = chord >= config_.obstacle_min_width;
    }
    if (obstacle)
      nearest = std::min(nearest, near_t);
    else
      commit(held, held_near);
    first = prev = nullptr;
    n = 0;
    near_t = RowEstimateResult::kInf;
    held = 0;
    held_near = RowEstimateResult::kInf;
  };

  std::size_t next = 0;
  for (std::size_t i = 0; i < scan.count; ++i)
  {
    if (next < pts.size() && pts[next].beam == i)
    {
      const ScanPoint& p = pts[next++];
      endRun();
      const double u = signedDistance(cl, p.x, p.y);
      const double t = alongLine(cl, p.x, p.y);
      const bool inside = t > 0.0 && std::fabs(u) < half;
      const bool jump = prev != nullptr && std::fabs(p.range - prev->range) > config_.obstacle_cluster_radius;
      const bool bridged = inside && prev != nullptr && gap > 0 && gap_unreadable && !jump;
      if (bridged)
      {
        held += gap_unknown;
        held_near = std::min(held_near, gap_near);
      }
      else
      {
        commit(gap_unknown, gap_near);
      }
      gap = 0;
      gap_unreadable = true;
      gap_unknown = 0;
      gap_near = RowEstimateResult::kInf;
      if (!inside)
      {
        close();
        continue;
      }
      if (prev != nullptr && !bridged && (p.beam > prev->beam + 2 || jump))
        close();
      if (first == nullptr)
        first = &p;
      prev = &p;
      ++n;
      near_t = std::min(near_t, t);
      continue;
    }
    ++gap;
    const float d = scan.ranges[i];
    if (!(std::isnan(d) || d < rmin))
    {
      gap_unreadable = false;
      endRun();
      continue;
    }
    const double ex = cy * bc[i] - sy * bs[i];
    const double ey = sy * bc[i] + cy * bs[i];
    const double s_max =
        range_limited ? scan.range_max : gridExit(config_.finder.grid, laser_in_ref.x, laser_in_ref.y, ex, ey);
    double depth = 0.0;
    double near = 0.0;
    if (corridorPart(lt, lu, dx * ex + dy * ey, -dy * ex + dx * ey, s_max, half, &depth, &near) &&
        depth >= config_.unknown_min_depth)
    {
      ++run;
      run_near = std::min(run_near, near);
    }
    else
    {
      endRun();
    }
  }
  endRun();
  commit(gap_unknown, gap_near);
  close();

  r->unknown_beams = unknown;
  if (unknown > 0)
  {
    r->unknown_distance = unknown_near;
    r->obstacle_distance = RowEstimateResult::kNaN;
  }
  else
  {
    r->obstacle_distance = nearest;
  }
}

void RowDetector::finish(RowEstimateResult* r, const ScanView& scan, const Pose2D& laser_in_ref)
{
  const double v = config_.confidence_votes;
  if (r->left_valid && r->right_valid)
  {
    const double wl = std::max(1, r->left_line.inliers);
    const double wr = std::max(1, r->right_line.inliers);
    // Average the two directions on the same branch before weighting.
    const double diff = wrapLineAngle(r->right_line.angle - r->left_line.angle);
    r->heading_error = wrapLineAngle(r->left_line.angle + diff * wr / (wl + wr));
    r->lateral_error = 0.5 * (r->left_line.offset + r->right_line.offset);
    r->confidence *= 0.5 * (std::min(1.0, r->left_line.votes / v) + std::min(1.0, r->right_line.votes / v));
  }
  else
  {
    const Line& l = r->left_valid ? r->left_line : r->right_line;
    r->heading_error = l.angle;
    r->lateral_error = r->left_valid ? l.offset - 0.5 * r->row_width : l.offset + 0.5 * r->row_width;
    r->confidence = 0.5 * std::min(1.0, l.votes / v);
  }
  r->centre_line.angle = r->heading_error;
  r->centre_line.offset = r->lateral_error;
  r->centre_line.votes = 0;

  if (r->left_valid)
  {
    r->left_distance = r->left_line.offset;
    r->left_angle = r->left_line.angle;
  }
  if (r->right_valid)
  {
    r->right_distance = -r->right_line.offset;
    r->right_angle = r->right_line.angle;
  }

  // End of row: the farthest inlier of the seen rows, unless a row runs on to the edge of the view.
  const double gate = config_.refine.initial_gate;
  const std::vector<ScanPoint>& pts = finder_.rasterizer().points();
  bool ended = true;
  double last = -RowEstimateResult::kInf;
  for (int side = 0; side < 2; ++side)
  {
    const bool seen = side == 0 ? r->left_valid : r->right_valid;
    if (!seen)
      continue;
    const Line& l = side == 0 ? r->left_line : r->right_line;
    const LineExtent e = lineExtent(pts, l, gate);
    if (!(e.along_max >= e.along_min))
      continue;
    last = std::max(last, e.along_max);
    if (e.along_max >= viewEnd(l, scan, laser_in_ref) - config_.end_of_row_margin)
      ended = false;
  }
  r->end_of_row_distance = ended && std::isfinite(last) ? std::max(0.0, last) : RowEstimateResult::kInf;
  searchCorridor(r, scan, laser_in_ref);
  r->valid = true;
  r->failure.clear();
}

const RowEstimateResult& RowDetector::detect(const ScanView& scan, const Pose2D& laser_in_ref)
{
  return detect(scan, laser_in_ref, RowEstimateResult::kNaN);
}

const RowEstimateResult& RowDetector::detect(const ScanView& scan, const Pose2D& laser_in_ref, double stamp)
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
  static const std::vector<Line> kNone;
  candidates_ = &kNone;

  if (scan.ranges == nullptr || scan.count == 0)
  {
    r.failure.assign("empty scan");
    return r;
  }
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0)
  {
    r.failure.assign("bad scan angles");
    return r;
  }
  if (!std::isfinite(laser_in_ref.x) || !std::isfinite(laser_in_ref.y) || !std::isfinite(laser_in_ref.yaw))
  {
    r.failure.assign("bad laser pose");
    return r;
  }
  candidates_ = &finder_.findLines(scan, laser_in_ref);
  const ScanRasterizer& ras = finder_.rasterizer();
  if (ras.points().empty())
  {
    r.failure.assign("no valid returns");
    return r;
  }
  if (ras.inGridCount() < static_cast<std::size_t>(config_.finder.threshold))
  {
    r.failure.assign("too few returns in the grid");
    return r;
  }
  if (candidates_->empty())
  {
    r.failure.assign("no line found");
    return r;
  }

  const std::vector<ScanPoint>& pts = ras.points();
  computeSupport();

  // Temporal consistency: the allowed change grows with the reference's age;
  // an old or future reference (clock jump) is not used.
  gate_active_ = false;
  if (config_.consistency_reject_limit > 0 && ref_valid_ && std::isfinite(stamp))
  {
    const double dt = stamp - ref_stamp_;
    if (dt >= 0.0 && dt <= config_.consistency_max_age)
    {
      gate_active_ = true;
      gate_offset_ = config_.consistency_offset + config_.consistency_offset_rate * dt;
      gate_angle_ = config_.consistency_angle + config_.consistency_angle_rate * dt;
    }
    else
    {
      ref_valid_ = false;
      inconsistent_ = 0;
    }
  }
  int li = -1;
  int ri = -1;
  int si = -1;
  bool found_pair = choosePair(&li, &ri, gate_active_);
  if (gate_active_ && !found_pair)
  {
    si = chooseSingle(true);
    if (si < 0)
    {
      // Only lines inconsistent with the recent estimate: a lone outlier (a
      // line through canopy or a gap) is dropped; a change that persists for
      // consistency_reject_limit scans is real and accepted.
      int l2 = -1;
      int r2 = -1;
      const bool any_pair = choosePair(&l2, &r2, false);
      const bool any = any_pair || chooseSingle(false) >= 0;
      if (any && holdOutlier(&r))
        return r;
      if (any)
      {
        gate_active_ = false;
        found_pair = any_pair;
        li = l2;
        ri = r2;
      }
    }
  }
  if (found_pair)
  {
    const Line& cl = (*candidates_)[static_cast<std::size_t>(li)];
    const Line& cr = (*candidates_)[static_cast<std::size_t>(ri)];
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
    if (gate_active_ &&
        !consistent(0.5 * (fl.offset + fr.offset), wrapLineAngle(fl.angle + 0.5 * wrapLineAngle(fr.angle - fl.angle))) &&
        holdOutlier(&r))
      return r;
    r.left_valid = r.right_valid = true;
    r.left_line = fl;
    r.right_line = fr;
    r.row_width = w;
    r.confidence = 1.0;
    if (width_measured_)
    {
      const double dw = (w - learned_width_) / config_.row_width_tolerance;
      r.confidence = std::exp(-0.5 * dw * dw);
      learned_width_ += config_.row_width_alpha * (w - learned_width_);
    }
    else
    {
      learned_width_ = w;
    }
    width_known_ = width_measured_ = true;
    rejected_pairs_ = 0;
    finish(&r, scan, laser_in_ref);
    accept(r, stamp);
    return r;
  }

  if (width_measured_ && pair_rejected_)
  {
    // Pairs keep disagreeing with the learned width: the lane may have changed.
    if (++rejected_pairs_ >= config_.relearn_after)
    {
      width_measured_ = false;
      rejected_pairs_ = 0;
    }
  }
  if (si < 0)
    si = chooseSingle(gate_active_);
  if (si < 0)
  {
    r.failure.assign("no row line with enough votes");
    return r;
  }
  if (!width_known_)
  {
    r.failure.assign("one row seen and no row width known");
    return r;
  }
  const Line fl = refineLine(pts, (*candidates_)[static_cast<std::size_t>(si)], config_.refine, &scratch_);
  if (gate_active_ &&
      !consistent(fl.offset > 0.0 ? fl.offset - 0.5 * learned_width_ : fl.offset + 0.5 * learned_width_, fl.angle) &&
      holdOutlier(&r))
    return r;
  if (fl.offset > 0.0)
  {
    r.left_valid = true;
    r.left_line = fl;
  }
  else
  {
    r.right_valid = true;
    r.right_line = fl;
  }
  r.row_width = learned_width_;
  finish(&r, scan, laser_in_ref);
  accept(r, stamp);
  return r;
}

}  // namespace orchard_perception
