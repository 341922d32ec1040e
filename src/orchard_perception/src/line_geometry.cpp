/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/line_geometry.h"

#include <cmath>

namespace orchard_perception
{
double wrapAngle(double a)
{
  a = std::remainder(a, 2.0 * M_PI);
  // remainder gives [-pi, pi]; the interval is half-open at -pi.
  if (a <= -M_PI)
    a += 2.0 * M_PI;
  return a;
}

double wrapLineAngle(double a)
{
  a = std::remainder(a, M_PI);
  if (a <= -M_PI_2)
    a += M_PI;
  return a;
}

namespace
{
// Sets l's direction to angle (rad, any branch) wrapped to (-pi/2, pi/2] and
// its offset (m, along the left normal of the unwrapped direction).
void setRowForm(double angle, double offset, Line* l)
{
  const double wrapped = wrapLineAngle(angle);
  // Wrapping by an odd multiple of pi flips the left normal.
  l->angle = wrapped;
  l->offset = std::cos(wrapped - angle) < 0.0 ? -offset : offset;
}
}  // namespace

Line fromNormalForm(const NormalLine& n)
{
  // Direction is the normal turned clockwise; the left normal of that
  // direction is then (cos theta, sin theta), so offset = r.
  Line l;
  setRowForm(n.theta - M_PI_2, n.r, &l);
  return l;
}

NormalLine toNormalForm(const Line& l)
{
  NormalLine n;
  n.theta = wrapAngle(l.angle + M_PI_2);
  n.r = l.offset;
  if (n.r < 0.0)
  {
    n.r = -n.r;
    n.theta = wrapAngle(n.theta + M_PI);
  }
  return n;
}

bool toSlopeIntercept(const NormalLine& n, double* slope, double* intercept)
{
  const double s = std::sin(n.theta);
  if (std::fabs(s) < 1e-9)
    return false;
  *slope = -std::cos(n.theta) / s;
  *intercept = n.r / s;
  return true;
}

Line transformLine(const Line& l, const Pose2D& child_in_parent)
{
  Line out = l;
  const double angle = l.angle + child_in_parent.yaw;
  const double nx = -std::sin(angle);
  const double ny = std::cos(angle);
  // A point p on the line maps to R p + t; n_parent = R n_child, so the
  // offset grows by n_parent . t.
  setRowForm(angle, l.offset + nx * child_in_parent.x + ny * child_in_parent.y, &out);
  return out;
}

double signedDistance(const Line& l, double x, double y)
{
  return -std::sin(l.angle) * x + std::cos(l.angle) * y - l.offset;
}

double alongLine(const Line& l, double x, double y) { return std::cos(l.angle) * x + std::sin(l.angle) * y; }

}  // namespace orchard_perception
