/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_SYNTHETIC_ORCHARD_H
#define ORCHARD_PERCEPTION_SYNTHETIC_ORCHARD_H

// Synthetic orchard lanes for tests and benchmarks: two rows of trunk circles
// (optionally canopies, jitter, gaps, clutter, obstacles), ray-cast from a
// laser mounted on the vehicle. Everything is built in the vehicle's
// reference frame (base_link), so the true lane errors are known exactly.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "orchard_perception/line_geometry.h"
#include "orchard_perception/ground_projection.h"
#include "orchard_perception/scan_rasterizer.h"

namespace orchard_perception
{
namespace synthetic
{
struct Circle
{
  double x, y, r;
};

struct LaneParams
{
  double lateral = 0.0;       // m, true (r_L - r_R)/2: signed perpendicular offset of the centreline, + left
  double heading = 0.0;       // rad, true row direction in the reference frame
  double row_width = 3.0;     // m, between the trunk centre lines
  double tree_spacing = 1.0;  // m
  double trunk_radius = 0.08;
  double along_start = -4.0;  // m, first tree along the lane (from the reference point's foot)
  double along_end = 40.0;    // m, last tree
  double jitter = 0.0;        // m, std dev of each trunk's position
  double missing_prob = 0.0;  // chance a tree is missing
  double canopy_prob = 0.0;   // chance a tree has a canopy circle seen by the scan
  double canopy_radius = 0.3;
  bool left_row = true;
  bool right_row = true;
  int clutter = 0;  // number of small clutter returns (weeds) in the lane
  double clutter_radius = 0.02;
  double clutter_along_max = 12.0;
};

struct ScanParams
{
  double resolution = M_PI / 180.0;  // rad
  double range_max = 80.0;           // m
  double noise = 0.0;                // m, std dev of the range noise
  Pose2D laser{ 1.8, 0.03, 0.01 };   // laser in the reference frame
};

// Left normal and direction of the lane.
inline void laneAxes(double heading, double* dx, double* dy, double* nx, double* ny)
{
  *dx = std::cos(heading);
  *dy = std::sin(heading);
  *nx = -*dy;
  *ny = *dx;
}

// Circles of the lane in the reference frame.
inline std::vector<Circle> makeLane(const LaneParams& p, std::mt19937* rng)
{
  std::vector<Circle> out;
  std::normal_distribution<double> jit(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double dx, dy, nx, ny;
  laneAxes(p.heading, &dx, &dy, &nx, &ny);
  for (int side = 0; side < 2; ++side)
  {
    if ((side == 0 && !p.left_row) || (side == 1 && !p.right_row))
      continue;
    const double o = p.lateral + (side == 0 ? 0.5 : -0.5) * p.row_width;
    for (double t = p.along_start; t <= p.along_end + 1e-9; t += p.tree_spacing)
    {
      const double j1 = p.jitter > 0.0 ? p.jitter * jit(*rng) : 0.0;
      const double j2 = p.jitter > 0.0 ? p.jitter * jit(*rng) : 0.0;
      const double miss = uni(*rng);
      const double can = uni(*rng);
      if (miss < p.missing_prob)
        continue;
      const double cx = (t + j1) * dx + (o + j2) * nx;
      const double cy = (t + j1) * dy + (o + j2) * ny;
      out.push_back({ cx, cy, p.trunk_radius });
      if (can < p.canopy_prob)
        out.push_back({ cx, cy, p.canopy_radius });
    }
  }
  std::uniform_real_distribution<double> along(0.5, p.clutter_along_max);
  std::uniform_real_distribution<double> across(-0.5 * p.row_width + 0.3, 0.5 * p.row_width - 0.3);
  for (int i = 0; i < p.clutter; ++i)
  {
    const double t = along(*rng);
    const double o = p.lateral + across(*rng);
    out.push_back({ t * dx + o * nx, t * dy + o * ny, p.clutter_radius });
  }
  return out;
}

// Ray-casts the circles from the laser; +Inf where nothing is hit within range_max.
// hit (optional): per beam, the index in circles of the circle it hit, -1 for none.
inline void castScan(const std::vector<Circle>& circles, const ScanParams& s, std::mt19937* rng,
                     std::vector<float>* ranges, ScanView* view, std::vector<int>* hit = nullptr)
{
  const int n = static_cast<int>(std::lround(M_PI / s.resolution)) + 1;
  ranges->assign(static_cast<std::size_t>(n), std::numeric_limits<float>::infinity());
  if (hit != nullptr)
    hit->assign(static_cast<std::size_t>(n), -1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < n; ++i)
  {
    const double a = -M_PI_2 + i * s.resolution + s.laser.yaw;
    const double ux = std::cos(a);
    const double uy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    int best_k = -1;
    for (std::size_t k = 0; k < circles.size(); ++k)
    {
      const Circle& c = circles[k];
      const double qx = s.laser.x - c.x;
      const double qy = s.laser.y - c.y;
      const double b = qx * ux + qy * uy;
      const double cc = qx * qx + qy * qy - c.r * c.r;
      const double disc = b * b - cc;
      if (disc < 0.0)
        continue;
      const double d = -b - std::sqrt(disc);
      if (d > 0.0 && d < best)
      {
        best = d;
        best_k = static_cast<int>(k);
      }
    }
    if (best <= s.range_max)
    {
      const double e = s.noise > 0.0 ? s.noise * noise(*rng) : 0.0;
      (*ranges)[static_cast<std::size_t>(i)] = static_cast<float>(best + e);
      if (hit != nullptr)
        (*hit)[static_cast<std::size_t>(i)] = best_k;
    }
  }
  view->ranges = ranges->data();
  view->count = ranges->size();
  view->angle_min = -M_PI_2;
  view->angle_increment = s.resolution;
  view->range_min = 0.05;
  view->range_max = s.range_max;
}

// Ray-casts a laser at `mount` (the reference frame's origin on the ground)
// on a chassis at (roll, pitch) (rad, REP 103) against gravity, in 3D:
// vertical trunks (the circles, infinitely tall) standing on a ground plane
// through the origin at (ground_roll, ground_pitch); each beam stops at the
// first trunk or the ground, +Inf beyond 80 m. Beams every `resolution` rad
// over -90..90 deg; noise (m, std dev) drawn from rng when > 0.
inline void castScan3D(const std::vector<Circle>& trunks, const Mount3D& mount, double roll, double pitch,
                       double ground_roll, double ground_pitch, double resolution, double noise, std::mt19937* rng,
                       std::vector<float>* ranges, ScanView* view)
{
  const Mount3D lev = Mount3D::fromRpy(0.0, 0.0, 0.0, roll, pitch, 0.0);
  const Mount3D g = Mount3D::fromRpy(0.0, 0.0, 0.0, ground_roll, ground_pitch, 0.0);
  const double n[3] = { g.r[2], g.r[5], g.r[8] };
  double a[9], o[3];
  for (int i = 0; i < 3; ++i)
  {
    o[i] = lev.r[3 * i] * mount.t[0] + lev.r[3 * i + 1] * mount.t[1] + lev.r[3 * i + 2] * mount.t[2];
    for (int j = 0; j < 3; ++j)
      a[3 * i + j] = lev.r[3 * i] * mount.r[j] + lev.r[3 * i + 1] * mount.r[3 + j] + lev.r[3 * i + 2] * mount.r[6 + j];
  }
  const int count = static_cast<int>(std::lround(M_PI / resolution)) + 1;
  ranges->assign(static_cast<std::size_t>(count), std::numeric_limits<float>::infinity());
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int b = 0; b < count; ++b)
  {
    const double al = -M_PI_2 + b * resolution;
    const double u[3] = { a[0] * std::cos(al) + a[1] * std::sin(al), a[3] * std::cos(al) + a[4] * std::sin(al),
                          a[6] * std::cos(al) + a[7] * std::sin(al) };
    const double uh = std::hypot(u[0], u[1]);
    double best = std::numeric_limits<double>::infinity();
    for (const Circle& c : trunks)
    {
      // 2D ray-circle along the horizontal direction, then back to the 3D length.
      const double ex = u[0] / uh, ey = u[1] / uh;
      const double qx = o[0] - c.x, qy = o[1] - c.y;
      const double bb = qx * ex + qy * ey;
      const double disc = bb * bb - (qx * qx + qy * qy - c.r * c.r);
      if (disc < 0.0)
        continue;
      const double s = (-bb - std::sqrt(disc)) / uh;
      if (s > 0.0)
        best = std::min(best, s);
    }
    const double nu = n[0] * u[0] + n[1] * u[1] + n[2] * u[2];
    if (nu < 0.0)
      best = std::min(best, -(n[0] * o[0] + n[1] * o[1] + n[2] * o[2]) / nu);
    if (best <= 80.0)
    {
      const double e = noise > 0.0 && rng != nullptr ? noise * gauss(*rng) : 0.0;
      (*ranges)[static_cast<std::size_t>(b)] = static_cast<float>(best + e);
    }
  }
  view->ranges = ranges->data();
  view->count = ranges->size();
  view->angle_min = -M_PI_2;
  view->angle_increment = resolution;
  view->range_min = 0.05;
  view->range_max = 80.0;
}

// A cast scan: the ranges and the view of them (the view points into ranges,
// so a Scan is moved, never copied).
struct Scan
{
  std::vector<float> ranges;
  ScanView view;
  Scan() = default;
  Scan(Scan&&) = default;
  Scan& operator=(Scan&&) = default;
  Scan(const Scan&) = delete;
  Scan& operator=(const Scan&) = delete;
};

// A circle `along` m ahead of the reference point's foot and `across` m left of the centreline.
inline Circle laneCircle(const LaneParams& lp, double along, double across, double radius)
{
  double dx, dy, nx, ny;
  laneAxes(lp.heading, &dx, &dy, &nx, &ny);
  const double u = lp.lateral + across;
  return { along * dx + u * nx, along * dy + u * ny, radius };
}

// A flat board `width` m wide across the centreline, its face `along` m ahead
// of the reference point (overlapping 5 cm circles, so no beam passes it).
inline std::vector<Circle> board(const LaneParams& lp, double along, double width)
{
  std::vector<Circle> out;
  for (double u = -0.5 * width; u <= 0.5 * width + 1e-9; u += 0.04)
    out.push_back(laneCircle(lp, along + 0.05, u, 0.05));
  return out;
}

// Along-lane coordinate (m) of the laser in the true lane.
inline double laserAlong(const LaneParams& lp, const ScanParams& sp)
{
  return std::cos(lp.heading) * sp.laser.x + std::sin(lp.heading) * sp.laser.y;
}

// A lane scanned once: makeLane() then castScan().
inline Scan castLane(const LaneParams& lp, const ScanParams& sp, std::mt19937* rng)
{
  Scan s;
  castScan(makeLane(lp, rng), sp, rng, &s.ranges, &s.view);
  return s;
}

// A lane with one object (a person, a vest, a box) scanned once; `on` lists
// the beams that hit the object, in beam order.
struct ObjectScene
{
  Scan scan;
  std::vector<std::size_t> on;
  ScanParams sp;
};

// The lane with `object` added, cast at res_deg (deg) with 2.5 cm range noise.
inline void objectScene(const LaneParams& lp, const std::vector<Circle>& object, double res_deg, std::mt19937* rng,
                        ObjectScene* o)
{
  o->sp = ScanParams();
  o->sp.resolution = res_deg * M_PI / 180.0;
  o->sp.noise = 0.025;
  std::vector<Circle> circles = makeLane(lp, rng);
  const int first_object = static_cast<int>(circles.size());
  circles.insert(circles.end(), object.begin(), object.end());
  std::vector<int> hit;
  castScan(circles, o->sp, rng, &o->scan.ranges, &o->scan.view, &hit);
  o->on.clear();
  for (std::size_t i = 0; i < hit.size(); ++i)
    if (hit[i] >= first_object)
      o->on.push_back(i);
}

}  // namespace synthetic
}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_SYNTHETIC_ORCHARD_H
