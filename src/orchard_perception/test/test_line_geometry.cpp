/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <cmath>

#include <gtest/gtest.h>

#include "orchard_perception/line_geometry.h"

using orchard_perception::Line;
using orchard_perception::NormalLine;
using orchard_perception::Pose2D;

namespace
{
const double kDeg = M_PI / 180.0;
}

// The paper's check value (section 3.1.1): r = 6.06, theta = 40 deg is y = -1.19 x + 9.4.
TEST(LineGeometry, PaperCheckLine)
{
  const NormalLine n{ 6.06, 40.0 * kDeg };
  double m = 0.0;
  double c = 0.0;
  ASSERT_TRUE(orchard_perception::toSlopeIntercept(n, &m, &c));
  EXPECT_NEAR(m, -1.19, 0.005);
  EXPECT_NEAR(c, 9.4, 0.05);

  // The same line in row form, and back.
  const Line l = orchard_perception::fromNormalForm(n);
  EXPECT_NEAR(l.angle, -50.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.offset, 6.06, 1e-12);
  const NormalLine back = orchard_perception::toNormalForm(l);
  EXPECT_NEAR(back.r, 6.06, 1e-12);
  EXPECT_NEAR(back.theta, 40.0 * kDeg, 1e-12);
  // Points of y = m x + c lie on the line.
  for (double x : { -3.0, 0.0, 2.5, 7.0 })
    EXPECT_NEAR(orchard_perception::signedDistance(l, x, m * x + c), 0.0, 1e-9);
}

TEST(LineGeometry, NormalFormWrapsToRowForm)
{
  // A row 1.5 m to the right, along x: normal pointing to -y.
  const Line r = orchard_perception::fromNormalForm(NormalLine{ 1.5, -M_PI_2 });
  EXPECT_NEAR(r.angle, 0.0, 1e-12);
  EXPECT_NEAR(r.offset, -1.5, 1e-12);
  // The same line with the opposite normal and negative r.
  const Line r2 = orchard_perception::fromNormalForm(NormalLine{ -1.5, M_PI_2 });
  EXPECT_NEAR(r2.angle, 0.0, 1e-12);
  EXPECT_NEAR(r2.offset, -1.5, 1e-12);
  // Lines along the y axis use angle pi/2, never -pi/2.
  const Line v = orchard_perception::fromNormalForm(NormalLine{ 2.0, M_PI });
  EXPECT_NEAR(v.angle, M_PI_2, 1e-12);
  EXPECT_NEAR(orchard_perception::signedDistance(v, -2.0, 5.0), 0.0, 1e-12);
}

TEST(LineGeometry, WrapAngles)
{
  EXPECT_NEAR(orchard_perception::wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(orchard_perception::wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(orchard_perception::wrapLineAngle(-M_PI_2), M_PI_2, 1e-12);
  EXPECT_NEAR(orchard_perception::wrapLineAngle(0.75 * M_PI), -0.25 * M_PI, 1e-12);
}

TEST(LineGeometry, TransformLineMatchesTransformedPoints)
{
  const Line l{ 0.3, -1.2 };
  const Pose2D t{ 2.57, -0.056, 2.8 * kDeg };
  const Line out = orchard_perception::transformLine(l, t);
  for (double s : { -4.0, 0.0, 3.0, 9.0 })
  {
    // A point on l in the child frame.
    const double px = s * std::cos(l.angle) - l.offset * std::sin(l.angle);
    const double py = s * std::sin(l.angle) + l.offset * std::cos(l.angle);
    const double qx = std::cos(t.yaw) * px - std::sin(t.yaw) * py + t.x;
    const double qy = std::sin(t.yaw) * px + std::cos(t.yaw) * py + t.y;
    EXPECT_NEAR(orchard_perception::signedDistance(out, qx, qy), 0.0, 1e-12);
  }
  EXPECT_NEAR(out.angle, 0.3 + 2.8 * kDeg, 1e-12);
}
