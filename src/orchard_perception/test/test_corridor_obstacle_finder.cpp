/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// CorridorObstacleFinder on its own, on synthetic lanes searched along the
// true centreline: obstacle clusters (width, points, range jumps), the
// unreadable-beam rule (depth along the lane, runs, beams inside a cluster)
// and the corridor's width.
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "orchard_perception/corridor_obstacle_finder.h"
#include "synthetic_orchard.h"

using namespace orchard_perception;  // NOLINT
namespace syn = orchard_perception::synthetic;

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();

// A 3 m lane, 0.1 m left of the vehicle, turned 2 deg.
syn::LaneParams testLane()
{
  syn::LaneParams lp;
  lp.lateral = 0.1;
  lp.heading = 2.0 * M_PI / 180.0;
  return lp;
}

// The true centreline of the lane.
Line centreOf(const syn::LaneParams& lp)
{
  Line l;
  l.angle = lp.heading;
  l.offset = lp.lateral;
  return l;
}

// The lane's row line `across` m left of its true centreline.
Line rowLine(const syn::LaneParams& lp, double across)
{
  Line l = centreOf(lp);
  l.offset += across;
  return l;
}

// Searches scene o along the lane's true centreline.
CorridorResult searchScene(const CorridorObstacleFinder& finder, const syn::LaneParams& lp, const syn::ObjectScene& o,
                           double row_width = 3.0)
{
  ScanRasterizer ras;
  ras.rasterize(o.scan.view, o.sp.laser);
  return finder.search(centreOf(lp), row_width, o.scan.view, o.sp.laser, ras);
}

bool isClear(const CorridorResult& c)
{
  return std::isinf(c.obstacle_distance) && c.obstacle_distance > 0.0 && std::isinf(c.unknown_distance) &&
         c.unknown_beams == 0;
}
}  // namespace

TEST(CorridorObstacleFinder, EmptyLaneIsClear)
{
  std::mt19937 rng(3);
  const syn::LaneParams lp = testLane();
  CorridorObstacleFinder f;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    syn::ObjectScene o;
    syn::objectScene(lp, {}, res, &rng, &o);
    EXPECT_TRUE(isClear(searchScene(f, lp, o))) << "res " << res;
  }
}

TEST(CorridorObstacleFinder, BoardIsFoundAtItsFace)
{
  std::mt19937 rng(5);
  const syn::LaneParams lp = testLane();
  CorridorObstacleFinder f;
  for (double ahead : { 2.0, 5.0, 9.0 })
  {
    const double along = syn::laserAlong(lp, syn::ScanParams()) + ahead;
    syn::ObjectScene o;
    syn::objectScene(lp, syn::board(lp, along, 0.5), 0.5, &rng, &o);
    ASSERT_GE(o.on.size(), 2u);
    const CorridorResult c = searchScene(f, lp, o);
    EXPECT_NEAR(c.obstacle_distance, along, 0.08) << "ahead " << ahead;
    EXPECT_TRUE(std::isinf(c.unknown_distance));
    EXPECT_EQ(c.unknown_beams, 0);
  }
}

TEST(CorridorObstacleFinder, ClusterNeedsItsWidthAndPoints)
{
  std::mt19937 rng(7);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 3.0;
  syn::ObjectScene weed;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 0.2, 0.03) }, 0.25, &rng, &weed);
  ASSERT_GE(weed.on.size(), 2u);  // hit by several beams, yet only 6 cm wide
  CorridorObstacleFinder f;
  EXPECT_TRUE(isClear(searchScene(f, lp, weed)));
  // The same weed is an obstacle once the width asked for is below its own.
  CorridorConfig narrow;
  narrow.obstacle_min_width = 0.02;
  EXPECT_NEAR(searchScene(CorridorObstacleFinder(narrow), lp, weed).obstacle_distance, along - 0.03, 0.08);
  // A board hit by fewer beams than obstacle_min_points is not an obstacle.
  syn::ObjectScene b;
  syn::objectScene(lp, syn::board(lp, along, 0.5), 1.0, &rng, &b);
  CorridorConfig many;
  many.obstacle_min_points = static_cast<int>(b.on.size()) + 1;
  EXPECT_TRUE(isClear(searchScene(CorridorObstacleFinder(many), lp, b)));
  many.obstacle_min_points = static_cast<int>(b.on.size());
  EXPECT_TRUE(std::isfinite(searchScene(CorridorObstacleFinder(many), lp, b).obstacle_distance));
}

TEST(CorridorObstacleFinder, ObstacleOutsideTheCorridorIsIgnored)
{
  std::mt19937 rng(9);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 4.0;
  syn::ObjectScene o;
  // A post 1.3 m left of the centreline: inside the lane, outside the corridor (1.2 m).
  syn::objectScene(lp, { syn::laneCircle(lp, along, 1.3 + 0.15, 0.15) }, 0.5, &rng, &o);
  ASSERT_GE(o.on.size(), 2u);
  CorridorObstacleFinder f;
  EXPECT_TRUE(isClear(searchScene(f, lp, o)));
  // Nor is anything when the corridor has no width (row_width <= 2 corridor_margin).
  syn::objectScene(lp, syn::board(lp, along, 0.5), 0.5, &rng, &o);
  EXPECT_TRUE(std::isfinite(searchScene(f, lp, o).obstacle_distance));
  EXPECT_TRUE(isClear(searchScene(f, lp, o, 0.6)));
}

TEST(CorridorObstacleFinder, UnreadableObjectMakesTheCorridorUnknownFromTheLaser)
{
  std::mt19937 rng(11);
  const syn::LaneParams lp = testLane();
  const double laser_along = syn::laserAlong(lp, syn::ScanParams());
  CorridorObstacleFinder f;
  syn::ObjectScene o;
  syn::objectScene(lp, { syn::laneCircle(lp, laser_along + 5.0, 0.0, 0.25) }, 0.5, &rng, &o);
  ASSERT_GE(o.on.size(), 2u);
  for (std::size_t i : o.on)
    o.scan.ranges[i] = kNaNf;
  const CorridorResult c = searchScene(f, lp, o);
  EXPECT_TRUE(std::isnan(c.obstacle_distance));
  // The rays start at the laser, which is inside the corridor.
  EXPECT_NEAR(c.unknown_distance, laser_along, 1e-6);
  EXPECT_EQ(c.unknown_beams, static_cast<int>(o.on.size()));
}

TEST(CorridorObstacleFinder, LoneUnreadableBeamIsADropout)
{
  std::mt19937 rng(13);
  const syn::LaneParams lp = testLane();
  CorridorObstacleFinder f;
  syn::ObjectScene o;
  syn::objectScene(lp, {}, 0.5, &rng, &o);
  const std::size_t ahead = o.scan.ranges.size() / 2;
  o.scan.ranges[ahead] = kNaNf;
  EXPECT_TRUE(isClear(searchScene(f, lp, o)));
  // Two in a row (obstacle_min_points) are not.
  o.scan.ranges[ahead + 1] = kNaNf;
  const CorridorResult c = searchScene(f, lp, o);
  EXPECT_TRUE(std::isnan(c.obstacle_distance));
  EXPECT_EQ(c.unknown_beams, 2);
}

TEST(CorridorObstacleFinder, SidewaysUnreadableBeamsDoNotLookIntoTheCorridor)
{
  std::mt19937 rng(17);
  const syn::LaneParams lp = testLane();
  syn::ObjectScene o;
  syn::objectScene(lp, {}, 0.5, &rng, &o);
  // The first beams point to the right (-90 deg): they cross the corridor
  // beside the scanner, a few cm along the lane.
  for (std::size_t i = 0; i < 8; ++i)
    o.scan.ranges[i] = kNaNf;
  EXPECT_TRUE(isClear(searchScene(CorridorObstacleFinder(), lp, o)));
  // With no depth asked for, any crossing counts.
  CorridorConfig any;
  any.unknown_min_depth = 0.0;
  EXPECT_TRUE(std::isnan(searchScene(CorridorObstacleFinder(any), lp, o).obstacle_distance));
}

TEST(CorridorObstacleFinder, UnreadableBeamsInsideAClusterAreThatObstacle)
{
  std::mt19937 rng(19);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 4.0;
  syn::ObjectScene o;
  syn::objectScene(lp, syn::board(lp, along, 0.5), 0.5, &rng, &o);
  ASSERT_GE(o.on.size(), 6u);
  for (std::size_t k = 2; k + 2 < o.on.size(); ++k)
    o.scan.ranges[o.on[k]] = kNaNf;
  const CorridorResult c = searchScene(CorridorObstacleFinder(), lp, o);
  EXPECT_NEAR(c.obstacle_distance, along, 0.08);
  EXPECT_EQ(c.unknown_beams, 0);
  EXPECT_TRUE(std::isinf(c.unknown_distance));
}

TEST(CorridorObstacleFinder, RejectsBadConfig)
{
  CorridorConfig c;
  c.corridor_margin = -0.1;
  EXPECT_THROW(CorridorObstacleFinder f(c), std::invalid_argument);
  c = CorridorConfig();
  c.obstacle_min_points = 0;
  EXPECT_EQ(c.validate(), "obstacle_min_points must be >= 1");
  c = CorridorConfig();
  c.obstacle_cluster_radius = 0.0;
  EXPECT_EQ(c.validate(), "obstacle_cluster_radius must be > 0");
  c = CorridorConfig();
  c.obstacle_min_width = -0.1;
  EXPECT_EQ(c.validate(), "obstacle_min_width must be >= 0");
  c = CorridorConfig();
  c.unknown_min_depth = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.validate(), "unknown_min_depth must be >= 0");
}

namespace
{
// A vehicle 1.2 m wide whose front is 0.3 m ahead of the test laser,
// turning on 3 m at the tightest.
CorridorConfig withVehicle()
{
  CorridorConfig c;
  c.vehicle_front = syn::ScanParams().laser.x + 0.3;
  c.vehicle_half_width = 0.6;
  c.vehicle_turn_radius = 3.0;
  return c;
}
}  // namespace

TEST(CorridorObstacleFinder, ReachIsTheVehicleWidthThenTheTurningCircle)
{
  const CorridorConfig c = withVehicle();
  const CorridorObstacleFinder f(c);
  const double band = c.vehicle_half_width + c.corridor_margin;  // 0.9 m
  // beside and behind the front: its own width and the margin
  EXPECT_TRUE(f.reachable(c.vehicle_front - 1.0, band - 0.01));
  EXPECT_FALSE(f.reachable(c.vehicle_front - 1.0, -(band + 0.01)));
  // 1.5 m ahead of the front a 3 m circle swings 3 - sqrt(9 - 2.25) = 0.402 m out
  EXPECT_TRUE(f.reachable(c.vehicle_front + 1.5, band + 0.39));
  EXPECT_FALSE(f.reachable(c.vehicle_front + 1.5, band + 0.41));
  // a turning radius ahead, anywhere
  EXPECT_TRUE(f.reachable(c.vehicle_front + 3.01, 100.0));
  // without a vehicle, everywhere
  EXPECT_TRUE(CorridorObstacleFinder().reachable(0.0, 100.0));
}

TEST(CorridorObstacleFinder, VehicleNeedsATurningRadius)
{
  CorridorConfig c = withVehicle();
  c.vehicle_turn_radius = 0.0;
  EXPECT_THROW(CorridorObstacleFinder{ c }, std::invalid_argument);
  c.vehicle_half_width = 0.0;  // no vehicle: no radius needed
  EXPECT_NO_THROW(CorridorObstacleFinder{ c });
}

TEST(CorridorObstacleFinder, PostBesideTheFrontIsBesideTheVehicle)
{
  std::mt19937 rng(13);
  const syn::LaneParams lp = testLane();
  const double laser = syn::laserAlong(lp, syn::ScanParams());
  // A post 1.05 m off the centreline (inside the 1.2 m lane corridor, as a
  // row's trunk is under a centreline fitted 0.3 m off) 0.2 m ahead of the
  // laser: beside the vehicle's front, which passes it 0.4 m clear.
  syn::ObjectScene beside;
  syn::objectScene(lp, { syn::laneCircle(lp, laser + 0.2, 1.05, 0.08) }, 0.5, &rng, &beside);
  ASSERT_GE(beside.on.size(), 2u);
  EXPECT_TRUE(std::isfinite(searchScene(CorridorObstacleFinder(), lp, beside).obstacle_distance));
  const CorridorObstacleFinder f(withVehicle());
  EXPECT_TRUE(isClear(searchScene(f, lp, beside)));
  // The same post in the vehicle's path just ahead of its front stays an obstacle ...
  syn::ObjectScene ahead;
  syn::objectScene(lp, { syn::laneCircle(lp, laser + 0.6, 0.0, 0.08) }, 0.5, &rng, &ahead);
  EXPECT_NEAR(searchScene(f, lp, ahead).obstacle_distance, laser + 0.6 - 0.08, 0.05);
  // ... and so does one off its path a turning radius ahead, in the lane corridor.
  syn::ObjectScene off;
  syn::objectScene(lp, { syn::laneCircle(lp, laser + 4.0, 1.0, 0.12) }, 0.5, &rng, &off);
  ASSERT_GE(off.on.size(), 2u);
  EXPECT_TRUE(std::isfinite(searchScene(f, lp, off).obstacle_distance));
}

TEST(CorridorObstacleFinder, ReturnsWithinTheMarginOfARowLineWhereItIsAreNotObstacles)
{
  // The left row line fitted 3 deg askew: 5 m ahead it runs 0.26 m inside
  // the corridor a width measured at the foot gives. A post just inside that
  // line there is the row's own (a canopy bulging over the line); the same
  // post in the middle of the lane stays an obstacle, and so does one in the
  // vehicle's own width however far the row lines close in.
  std::mt19937 rng(17);
  const syn::LaneParams lp = testLane();
  const double laser = syn::laserAlong(lp, syn::ScanParams());
  const double along = laser + 3.0;
  Line left = centreOf(lp);
  left.offset += 1.5;
  left.angle -= 3.0 * M_PI / 180.0;
  Line right = centreOf(lp);
  right.offset -= 1.5;
  // where the askew left line crosses the post's along-lane place, 0.2 m inside it
  const double across = 1.5 - along * std::tan(3.0 * M_PI / 180.0) - 0.2 - 0.08;
  syn::ObjectScene o;
  syn::objectScene(lp, { syn::laneCircle(lp, along, across, 0.1) }, 0.25, &rng, &o);
  ASSERT_GE(o.on.size(), 2u);
  CorridorObstacleFinder f;
  ScanRasterizer ras;
  ras.rasterize(o.scan.view, o.sp.laser);
  ASSERT_LT(across - 0.1, 1.2);  // inside the corridor of the width at the foot ...
  EXPECT_TRUE(std::isfinite(f.search(centreOf(lp), 3.0, o.scan.view, o.sp.laser, ras).obstacle_distance));
  // ... not inside the margin of the row line where it is
  EXPECT_TRUE(isClear(f.search(centreOf(lp), 3.0, o.scan.view, o.sp.laser, ras, &left, &right)));
  syn::ObjectScene mid;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 0.0, 0.1) }, 0.25, &rng, &mid);
  ras.rasterize(mid.scan.view, mid.sp.laser);
  EXPECT_NEAR(f.search(centreOf(lp), 3.0, mid.scan.view, mid.sp.laser, ras, &left, &right).obstacle_distance,
              along - 0.1, 0.08);
  // Row lines closing in to 0.5 m of the centre: the post in the middle is
  // outside their margins, yet within a 1.2 m wide vehicle's body.
  Line l_in = centreOf(lp);
  l_in.offset += 0.35;
  Line r_in = centreOf(lp);
  r_in.offset -= 0.35;
  EXPECT_TRUE(isClear(f.search(centreOf(lp), 3.0, mid.scan.view, mid.sp.laser, ras, &l_in, &r_in)));
  const CorridorObstacleFinder fv(withVehicle());
  EXPECT_TRUE(
      std::isfinite(fv.search(centreOf(lp), 3.0, mid.scan.view, mid.sp.laser, ras, &l_in, &r_in).obstacle_distance));
}

TEST(CorridorObstacleFinder, ARowLineOfScatteredReturnsKeepsTheCorridorFurtherInside)
{
  // A post 0.4 m inside the left row line, 5 m ahead: outside corridor_margin
  // (0.3 m), an obstacle beside a line fitted to trunks (rms 0.03 m); inside
  // corridor_margin_rms (4) times a crown row's rms of 0.15 m, a bulge of
  // that row. In the middle of the lane it is an obstacle beside either.
  std::mt19937 rng(19);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 5.0;
  Line left = rowLine(lp, 1.5);
  Line right = rowLine(lp, -1.5);
  syn::ObjectScene o;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 1.5 - 0.4 - 0.08, 0.08) }, 0.25, &rng, &o);
  ASSERT_GE(o.on.size(), 2u);
  syn::ObjectScene mid;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 0.0, 0.08) }, 0.25, &rng, &mid);
  CorridorObstacleFinder f;
  ASSERT_EQ(f.config().corridor_margin_rms, 4.0);
  ScanRasterizer ras;
  for (double rms : { 0.0, 0.03, 0.15 })
  {
    left.rms = right.rms = rms;
    ras.rasterize(o.scan.view, o.sp.laser);
    const CorridorResult beside = f.search(centreOf(lp), 3.0, o.scan.view, o.sp.laser, ras, &left, &right);
    if (rms < 0.1)
      EXPECT_NEAR(beside.obstacle_distance, along - 0.08, 0.08) << "rms " << rms;
    else
      EXPECT_TRUE(isClear(beside)) << "rms " << rms;
    ras.rasterize(mid.scan.view, mid.sp.laser);
    EXPECT_NEAR(f.search(centreOf(lp), 3.0, mid.scan.view, mid.sp.laser, ras, &left, &right).obstacle_distance,
                along - 0.08, 0.08)
        << "rms " << rms;
  }
  // corridor_margin_rms 0: the fixed margin alone, whatever the rms
  CorridorConfig c;
  c.corridor_margin_rms = 0.0;
  const CorridorObstacleFinder f0(c);
  ras.rasterize(o.scan.view, o.sp.laser);
  EXPECT_TRUE(
      std::isfinite(f0.search(centreOf(lp), 3.0, o.scan.view, o.sp.laser, ras, &left, &right).obstacle_distance));
  c.corridor_margin_rms = -1.0;
  EXPECT_THROW(CorridorObstacleFinder bad(c), std::invalid_argument);
}

TEST(CorridorObstacleFinder, ACrownThatRunsOnIntoItsRowIsTheRowsOwn)
{
  // A crown of 0.75 m radius on the left row line 4 m ahead bulges 0.75 m
  // into a 3 m lane: 0.45 m inside the corridor's margin of the line, 0.15 m
  // off a 1.2 m wide body, within its reach. Its returns run on without a
  // range jump into the row's own band beside the line: the row's geometry,
  // not an obstacle. A post standing free at the crown's depth is one; so
  // is a crown that reaches into the body's width.
  std::mt19937 rng(23);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 4.0;
  Line left = rowLine(lp, 1.5);
  Line right = rowLine(lp, -1.5);
  const CorridorObstacleFinder f(withVehicle());
  ScanRasterizer ras;
  auto search = [&](const syn::ObjectScene& o)
  {
    ras.rasterize(o.scan.view, o.sp.laser);
    return f.search(centreOf(lp), 3.0, o.scan.view, o.sp.laser, ras, &left, &right);
  };
  syn::ObjectScene crown;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 1.5, 0.75) }, 0.5, &rng, &crown);
  ASSERT_GE(crown.on.size(), 10u);
  EXPECT_TRUE(isClear(search(crown)));
  // the rule is what clears it: without the row lines the crown is an obstacle
  ras.rasterize(crown.scan.view, crown.sp.laser);
  EXPECT_TRUE(std::isfinite(f.search(centreOf(lp), 3.0, crown.scan.view, crown.sp.laser, ras).obstacle_distance));
  syn::ObjectScene post;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 1.5 - 0.75 + 0.1, 0.1) }, 0.5, &rng, &post);
  ASSERT_GE(post.on.size(), 2u);
  EXPECT_NEAR(search(post).obstacle_distance, along - 0.1, 0.1);
  syn::ObjectScene deep;
  syn::objectScene(lp, { syn::laneCircle(lp, along, 1.3, 1.1) }, 0.5, &rng, &deep);
  const CorridorResult d = search(deep);
  EXPECT_TRUE(std::isfinite(d.obstacle_distance))
      << d.obstacle_distance << " " << d.nearest_obstacle << " " << d.unknown_beams;
}

TEST(CorridorObstacleFinder, NearestObstacleIsKeptWhenUnreadableBeamsAlsoHideTheCorridor)
{
  std::mt19937 rng(19);
  const syn::LaneParams lp = testLane();
  const double along = syn::laserAlong(lp, syn::ScanParams()) + 3.0;
  syn::ObjectScene o;
  syn::objectScene(lp, syn::board(lp, along, 0.5), 0.5, &rng, &o);
  ASSERT_GE(o.on.size(), 2u);
  // five beams 14-16 deg off the lane, beside the board, read NaN (a vest)
  const std::size_t mid = o.scan.ranges.size() / 2;
  for (std::size_t k = mid + 28; k < mid + 33; ++k)
    o.scan.ranges[k] = kNaNf;
  const CorridorResult c = searchScene(CorridorObstacleFinder(), lp, o);
  EXPECT_TRUE(std::isnan(c.obstacle_distance));
  EXPECT_GT(c.unknown_beams, 0);
  EXPECT_NEAR(c.nearest_obstacle, along, 0.08);
}
