/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/corridor_obstacle_finder.h"

#include <algorithm>
#include <cmath>

#include "orchard_perception/config_check.h"

namespace orchard_perception
{
std::string CorridorConfig::validate() const
{
  return ConfigCheck()
      .atLeast({ { "corridor_margin", corridor_margin }, { "corridor_margin_rms", corridor_margin_rms } }, 0.0)
      .atLeast("obstacle_min_points", obstacle_min_points, 1)
      .greater("obstacle_cluster_radius", obstacle_cluster_radius, 0.0)
      .atLeast({ { "obstacle_min_width", obstacle_min_width }, { "unknown_min_depth", unknown_min_depth } }, 0.0)
      .atLeast("vehicle_half_width", vehicle_half_width, 0.0)
      .require(std::isfinite(vehicle_front), "vehicle_front", "finite")
      .require(vehicle_half_width == 0.0 || (std::isfinite(vehicle_turn_radius) && vehicle_turn_radius > 0.0),
               "vehicle_turn_radius", "> 0 and finite when vehicle_half_width > 0")
      .error();
}

namespace
{
const double kInf = std::numeric_limits<double>::infinity();

// The part of the ray (t0 + s at, u0 + s au), s in [0, s_max], in lane
// coordinates (t along the lane, u across it, m) that lies inside the corridor
// t > 0, |u| < half. False when the ray misses the corridor; else *depth is
// the along-lane length of that part (m) and *nearest its smallest t (m).
bool corridorPart(double t0, double u0, double at, double au, double s_max, double half, double* depth, double* nearest)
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
  double hi = kInf;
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

CorridorObstacleFinder::CorridorObstacleFinder(const CorridorConfig& config)
  : config_(validated(config, "CorridorConfig"))
{
}

bool CorridorObstacleFinder::reachable(double x, double y) const
{
  const CorridorConfig& c = config_;
  if (!(c.vehicle_half_width > 0.0))
    return true;
  const double ahead = x - c.vehicle_front;
  const double r = c.vehicle_turn_radius;
  if (ahead >= r)
    return true;
  // The sideways offset base_link's path reaches on a circle of radius r
  // after `ahead` m. A lane-following vehicle's front follows that path; at
  // full lock its front corners swing wider (see the class comment).
  const double swing = ahead > 0.0 ? r - std::sqrt(r * r - ahead * ahead) : 0.0;
  return std::fabs(y) < c.vehicle_half_width + c.corridor_margin + swing;
}

CorridorResult CorridorObstacleFinder::search(const Line& centre, double row_width, const ScanView& scan,
                                              const Pose2D& laser_in_ref, const ScanRasterizer& rasterizer,
                                              const Line* left, const Line* right) const
{
  CorridorResult out;
  const double half = 0.5 * row_width - config_.corridor_margin;
  if (!(half > 0.0))
    return out;
  const Line& cl = centre;
  const double dx = std::cos(cl.angle);
  const double dy = std::sin(cl.angle);
  // Each row line's inset: wider for a row whose returns scatter about it.
  const double m = config_.corridor_margin;
  const double m_left = left != nullptr ? std::max(m, config_.corridor_margin_rms * left->rms) : m;
  const double m_right = right != nullptr ? std::max(m, config_.corridor_margin_rms * right->rms) : m;
  const double lt = alongLine(cl, laser_in_ref.x, laser_in_ref.y);
  const double lu = signedDistance(cl, laser_in_ref.x, laser_in_ref.y);
  const double cy = std::cos(laser_in_ref.yaw);
  const double sy = std::sin(laser_in_ref.yaw);
  const bool range_limited = std::isfinite(scan.range_max) && scan.range_max > 0.0;
  // The same limit as the rasteriser's: below it a value is not a return.
  const float rmin = static_cast<float>(std::isfinite(scan.range_min) ? scan.range_min : 0.0);
  const ScanRasterizer& ras = rasterizer;
  const std::vector<ScanPoint>& pts = ras.points();
  const std::vector<float>& bc = ras.beamCos();
  const std::vector<float>& bs = ras.beamSin();
  const double inc = std::fabs(scan.angle_increment);
  const int min_points = config_.obstacle_min_points;

  double nearest = kInf;
  int unknown = 0;
  double unknown_near = kInf;
  // The open cluster, and the unknown runs bridged into it.
  const ScanPoint* first = nullptr;
  const ScanPoint* prev = nullptr;
  int n = 0;
  double near_t = kInf;
  // Whether the open cluster runs on, without a range jump, into a row's
  // own returns (a crown bulging from its row), and whether it reaches into
  // the body's width.
  bool attached = false;
  bool in_way = false;
  // The last return of any kind, and whether it lay on a row's side of the corridor.
  const ScanPoint* last = nullptr;
  bool last_row_side = false;
  int held = 0;
  double held_near = kInf;
  // The beams since the last return: how many, whether all are unreadable,
  // and the unknown runs among them.
  int gap = 0;
  bool gap_unreadable = true;
  int gap_unknown = 0;
  double gap_near = kInf;
  // The current run of unreadable beams that look into the corridor.
  int run = 0;
  double run_near = kInf;

  auto endRun = [&]()
  {
    if (run >= min_points)
    {
      gap_unknown += run;
      gap_near = std::min(gap_near, run_near);
    }
    run = 0;
    run_near = kInf;
  };
  auto commit = [&](int beams, double near)
  {
    if (beams <= 0)
      return;
    unknown += beams;
    unknown_near = std::min(unknown_near, near);
  };
  auto close = [&]()
  {
    bool obstacle = false;
    if (first != nullptr && n >= min_points)
    {
      const double span = inc * static_cast<double>(prev->beam - first->beam);
      const double chord = (first->range + prev->range) * std::sin(0.5 * span);
      obstacle = chord >= config_.obstacle_min_width && (in_way || !attached);
    }
    if (obstacle)
      nearest = std::min(nearest, near_t);
    else
      commit(held, held_near);
    first = prev = nullptr;
    n = 0;
    near_t = kInf;
    attached = false;
    in_way = false;
    held = 0;
    held_near = kInf;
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
      // Within the body's own width straight ahead is in the vehicle's way,
      // however the row lines close in.
      const bool own_way = config_.vehicle_half_width > 0.0 && std::fabs(p.y) < config_.vehicle_half_width;
      const bool between = left == nullptr || right == nullptr || own_way ||
                           (signedDistance(*left, p.x, p.y) <= -m_left && signedDistance(*right, p.x, p.y) >= m_right);
      const bool inside = t > 0.0 && std::fabs(u) < half && between && reachable(p.x, p.y);
      const bool jump = prev != nullptr && std::fabs(p.range - prev->range) > config_.obstacle_cluster_radius;
      // On a row's side of its line's inset: one of the row's own returns.
      const bool row_side = t > 0.0 && !between;
      const bool joins_last = last != nullptr && p.beam <= last->beam + 2 &&
                              std::fabs(p.range - last->range) <= config_.obstacle_cluster_radius;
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
      gap_near = kInf;
      if (!inside)
      {
        if (first != nullptr && row_side && joins_last)
          attached = true;
        close();
        last = &p;
        last_row_side = row_side;
        continue;
      }
      if (prev != nullptr && !bridged && (p.beam > prev->beam + 2 || jump))
        close();
      if (first == nullptr)
      {
        first = &p;
        attached = last_row_side && joins_last;
      }
      in_way = in_way || own_way;
      prev = &p;
      last = &p;
      last_row_side = false;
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
        range_limited ? scan.range_max : gridExit(ras.config(), laser_in_ref.x, laser_in_ref.y, ex, ey);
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

  out.unknown_beams = unknown;
  out.nearest_obstacle = nearest;
  if (unknown > 0)
  {
    out.unknown_distance = unknown_near;
    out.obstacle_distance = std::numeric_limits<double>::quiet_NaN();
  }
  else
  {
    out.obstacle_distance = nearest;
  }
  return out;
}

}  // namespace orchard_perception
