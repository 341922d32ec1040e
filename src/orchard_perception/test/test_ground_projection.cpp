/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// GroundProjection: a tilted scan plane over tree trunks and a ground plane,
// cast in 3D here, then through the projection into the row detector.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "orchard_perception/ground_projection.h"
#include "orchard_perception/row_detector.h"
#include "synthetic_orchard.h"
#include "test_util.h"

using namespace orchard_perception;  // NOLINT
namespace syn = orchard_perception::synthetic;

namespace
{
const double kDeg = M_PI / 180.0;
const double kInf = std::numeric_limits<double>::infinity();

// The tractor's laser: 2.87 m ahead of base_link, 0.7 m above the ground.
Mount3D tractorMount() { return Mount3D::fromRpy(2.87, -0.056, 0.70, 0.0, 0.0, 2.8 * kDeg); }

// A scene: vertical trunks (infinitely tall) on a ground plane through
// base_link's origin at (ground_roll, ground_pitch) against gravity.
struct Scene3D
{
  std::vector<syn::Circle> trunks;
  double ground_roll = 0.0;
  double ground_pitch = 0.0;
};

// Casts the laser at `mount` on a chassis at (roll, pitch) (rad) against gravity, at res (rad).
void cast3D(const Scene3D& sc, const Mount3D& mount, double roll, double pitch, double res, std::vector<float>* ranges,
            ScanView* view)
{
  syn::castScan3D(sc.trunks, mount, roll, pitch, sc.ground_roll, sc.ground_pitch, res, 0.0, nullptr, ranges, view);
}

// Two rows 3 m apart, centred on base_link, trees every metre from -4 to 40 m.
Scene3D lane(double lateral = 0.0)
{
  syn::LaneParams lp;
  lp.lateral = lateral;
  lp.trunk_radius = 0.08;
  std::mt19937 rng(3);
  Scene3D s;
  s.trunks = syn::makeLane(lp, &rng);
  return s;
}

// The planar pose the detector is given without the projection.
Pose2D planar(const Mount3D& m) { return { m.t[0], m.t[1], std::atan2(m.r[3], m.r[0]) }; }

// A ground plane settled at (roll, pitch): 30 s of that attitude at 100 Hz.
void settle(GroundProjection* gp, double roll, double pitch)
{
  for (int i = 0; i < 3000; ++i)
    gp->addAttitude(roll, pitch, 0.0, 0.01 * i);
}

}  // namespace

TEST(GroundConfig, ValidateNamesTheBadField)
{
  EXPECT_EQ(GroundConfig().validate(), "");
  GroundConfig c;
  c.ground_clearance = -0.1;
  EXPECT_EQ(c.validate().rfind("ground_clearance", 0), 0u) << c.validate();
  c = GroundConfig();
  c.ground_min_range = std::nan("");
  EXPECT_EQ(c.validate().rfind("ground_min_range", 0), 0u) << c.validate();
  c = GroundConfig();
  c.ground_time_constant = 0.0;
  EXPECT_EQ(c.validate().rfind("ground_time_constant", 0), 0u) << c.validate();
  EXPECT_THROW(GroundProjection{ c }, std::invalid_argument);
}

TEST(GroundProjection, ALevelMountWithoutAttitudePassesTheScanThrough)
{
  std::vector<float> ranges;
  ScanView v;
  const Mount3D m = tractorMount();
  cast3D(lane(), m, 0.0, 0.0, kDeg, &ranges, &v);
  GroundProjection gp;
  Pose2D p;
  const ScanView out = gp.project(v, m, false, 0.0, 0.0, 0.0, &p);
  EXPECT_EQ(out.ranges, v.ranges);
  EXPECT_DOUBLE_EQ(p.x, 2.87);
  EXPECT_DOUBLE_EQ(p.y, -0.056);
  EXPECT_NEAR(p.yaw, 2.8 * kDeg, 1e-12);
  EXPECT_EQ(out.ground_cx, 0.0);
  EXPECT_EQ(out.ground_cy, 0.0);
  EXPECT_EQ(gp.groundReturns(), 0);
}

// The ground plane is the attitude low-passed: after one time constant a
// step has come 1 - 1/e of the way, and an older reading restarts it.
TEST(GroundProjection, GroundPlaneFollowsTheAttitudeWithItsTimeConstant)
{
  GroundConfig c;
  c.ground_time_constant = 2.0;
  GroundProjection gp(c);
  EXPECT_FALSE(gp.hasGroundPlane());
  gp.addAttitude(0.0, 0.0, 0.0, 10.0);
  for (int i = 1; i <= 200; ++i)
    gp.addAttitude(0.1, -0.05, 0.0, 10.0 + 0.01 * i);
  // the plane's normal is low-passed: for small angles its roll and pitch are
  EXPECT_NEAR(gp.groundRoll(), 0.1 * (1.0 - std::exp(-1.0)), 2e-3);
  EXPECT_NEAR(gp.groundPitch(), -0.05 * (1.0 - std::exp(-1.0)), 2e-3);
  gp.addAttitude(0.02, 0.03, 0.0, 5.0);
  EXPECT_NEAR(gp.groundRoll(), 0.02, 1e-12);
  EXPECT_NEAR(gp.groundPitch(), 0.03, 1e-12);
  gp.addAttitude(std::nan(""), 0.0, 0.0, 6.0);
  EXPECT_NEAR(gp.groundRoll(), 0.02, 1e-12);
}

// The plane is held in a frame fixed in yaw: climbing a 5 deg slope, then
// turned about on the headland (half a second) and coming down it, the
// tractor is pitched 5 deg nose down on ground that falls as much ahead:
// still no ground return. Held as body angles, the plane would be 10 deg
// off and every return beyond 5 m would be taken out as ground.
TEST(GroundProjection, AHeadlandTurnOnASlopeKeepsTheSlopeAsTheGround)
{
  const Mount3D m = tractorMount();
  const double slope = 5.0 * kDeg;
  GroundProjection gp;
  for (int i = 0; i < 3000; ++i)
    gp.addAttitude(0.0, -slope, 0.0, 0.01 * i);
  for (int i = 0; i < 50; ++i)
    gp.addAttitude(0.0, slope, M_PI, 30.0 + 0.01 * i);
  EXPECT_NEAR(gp.groundPitch(), slope, 1e-6);
  Scene3D sc = lane();
  sc.ground_pitch = slope;
  std::vector<float> ranges;
  ScanView v;
  cast3D(sc, m, 0.0, slope, 0.5 * kDeg, &ranges, &v);
  Pose2D p;
  const ScanView out = gp.project(v, m, true, 0.0, slope, M_PI, &p);
  EXPECT_EQ(gp.groundReturns(), 0);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.end_of_row_distance, kInf);
}

// The nose pitched 4 deg down by a bump on level ground: the plane meets the
// ground about 10 m ahead, a wall of returns across the lane. Taken as
// planar it is an obstacle; projected it is ground, the corridor is clear
// and the rows run on past it.
TEST(GroundProjection, GroundReturnsOfAPitchedPlaneAreNeitherRowsNorObstacles)
{
  const Mount3D m = tractorMount();
  const double pitch = 4.0 * kDeg;
  std::vector<float> ranges;
  ScanView v;
  cast3D(lane(), m, 0.0, pitch, 0.5 * kDeg, &ranges, &v);

  RowDetector planar_det;
  const RowEstimateResult raw = planar_det.detect(v, planar(m));
  ASSERT_TRUE(raw.valid) << raw.failure;
  EXPECT_TRUE(std::isfinite(raw.obstacle_distance)) << "the ground should look like an obstacle when planar";
  EXPECT_TRUE(std::isfinite(raw.end_of_row_distance)) << "and the rows should look as if they end at it";

  GroundProjection gp;
  settle(&gp, 0.0, 0.0);
  Pose2D p;
  const ScanView out = gp.project(v, m, true, 0.0, pitch, 0.0, &p);
  EXPECT_GT(gp.groundReturns(), 20);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.obstacle_distance, kInf);
  EXPECT_EQ(r.end_of_row_distance, kInf) << "the horizon hides the rows, they have not ended";
  EXPECT_NEAR(r.lateral_error, 0.0, 0.01);
  EXPECT_NEAR(r.heading_error, 0.0, 0.5 * kDeg);
}

// Rolled 4 deg on a 4 deg cross slope (settled: the ground is the slope),
// the scanner 0.7 m up stands 4.9 cm downhill of base_link: taken as planar
// the lane looks that much off; projected, the trees stand where they are,
// and no return is ground, for the plane is parallel to the slope.
TEST(GroundProjection, ARolledChassisPlacesTheRowsWhereTheTreesStand)
{
  const Mount3D m = tractorMount();
  const double roll = 4.0 * kDeg;
  Scene3D sc = lane(0.2);
  sc.ground_roll = roll;
  std::vector<float> ranges;
  ScanView v;
  cast3D(sc, m, roll, 0.0, 0.5 * kDeg, &ranges, &v);

  RowDetector planar_det;
  const RowEstimateResult raw = planar_det.detect(v, planar(m));
  ASSERT_TRUE(raw.valid) << raw.failure;
  EXPECT_GT(std::fabs(raw.lateral_error - 0.2), 0.04) << raw.lateral_error;
  // The same lane scanned level on level ground: what the projection should give.
  std::vector<float> level_ranges;
  ScanView lv;
  cast3D(lane(0.2), m, 0.0, 0.0, 0.5 * kDeg, &level_ranges, &lv);
  RowDetector level_det;
  const RowEstimateResult level = level_det.detect(lv, planar(m));
  ASSERT_TRUE(level.valid) << level.failure;

  GroundProjection gp;
  settle(&gp, roll, 0.0);
  Pose2D p;
  const ScanView out = gp.project(v, m, true, roll, 0.0, 0.0, &p);
  EXPECT_EQ(gp.groundReturns() + gp.nearGroundReturns(), 0);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_NEAR(r.lateral_error, 0.2, 0.01);
  EXPECT_NEAR(r.lateral_error, level.lateral_error, 0.005);
  EXPECT_NEAR(r.row_width, level.row_width, 0.01);
  EXPECT_EQ(r.obstacle_distance, kInf);
}

// Climbing a steady 5 deg slope the chassis is pitched 5 deg nose up and the
// ground ahead rises as much: nothing is ground. Seen against gravity alone
// (a ground plane just started at level) the plane would seem to rise off
// the ground and the same scan would still hold no ground return: what
// matters is the chassis' tilt against the settled plane.
TEST(GroundProjection, ASteadySlopeIsNotGround)
{
  const Mount3D m = tractorMount();
  const double pitch = -5.0 * kDeg;
  Scene3D sc = lane();
  sc.ground_pitch = pitch;
  std::vector<float> ranges;
  ScanView v;
  cast3D(sc, m, 0.0, pitch, 0.5 * kDeg, &ranges, &v);
  GroundProjection gp;
  settle(&gp, 0.0, pitch);
  Pose2D p;
  const ScanView out = gp.project(v, m, true, 0.0, pitch, 0.0, &p);
  EXPECT_EQ(gp.groundReturns() + gp.nearGroundReturns(), 0);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.obstacle_distance, kInf);
  EXPECT_EQ(r.end_of_row_distance, kInf);
}

// Pitched 7 deg down (about base_link, the laser then 0.35 m up) the plane
// meets the ground 2.8 m ahead of the laser, nearer than ground_min_range:
// those returns are kept, so the ground there is an obstacle, as it is
// without the projection; nothing that near is ever taken out.
TEST(GroundProjection, AGroundHitNearerThanTheMinimumRangeIsKept)
{
  const Mount3D m = tractorMount();
  const double pitch = 7.0 * kDeg;
  std::vector<float> ranges;
  ScanView v;
  cast3D(lane(), m, 0.0, pitch, 0.5 * kDeg, &ranges, &v);
  GroundProjection gp;
  settle(&gp, 0.0, 0.0);
  Pose2D p;
  const ScanView out = gp.project(v, m, true, 0.0, pitch, 0.0, &p);
  EXPECT_GT(gp.nearGroundReturns(), 10);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  // along the lane from base_link's foot: the laser is 2.87 m ahead of it
  EXPECT_LT(r.obstacle_distance, p.x + gp.config().ground_min_range) << r.obstacle_distance;
}

// Without an IMU, a laser mounted pitched down on a level chassis is
// projected by its own tilt: its ground returns are taken out too.
TEST(GroundProjection, AMountPitchedDownIsProjectedWithoutAnAttitude)
{
  const Mount3D m = Mount3D::fromRpy(2.87, -0.056, 0.70, 0.0, 4.0 * kDeg, 2.8 * kDeg);
  std::vector<float> ranges;
  ScanView v;
  cast3D(lane(), m, 0.0, 0.0, 0.5 * kDeg, &ranges, &v);
  GroundProjection gp;
  Pose2D p;
  const ScanView out = gp.project(v, m, false, 0.0, 0.0, 0.0, &p);
  EXPECT_NE(out.ranges, v.ranges);
  EXPECT_GT(gp.groundReturns(), 20);
  RowDetector det;
  const RowEstimateResult& r = det.detect(out, p);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.obstacle_distance, kInf);
  EXPECT_NEAR(r.lateral_error, 0.0, 0.01);
}

// Non-returns keep their REP 117 meaning, and once its buffers have grown
// project() allocates nothing.
TEST(GroundProjection, KeepsNonReturnsAndAllocatesNothingOnceGrown)
{
  const Mount3D m = tractorMount();
  std::vector<float> ranges;
  ScanView v;
  cast3D(lane(), m, 0.0, 2.0 * kDeg, kDeg, &ranges, &v);
  ranges[3] = std::numeric_limits<float>::quiet_NaN();
  ranges[4] = -std::numeric_limits<float>::infinity();
  ranges[5] = 0.01f;  // below range_min
  GroundProjection gp;
  settle(&gp, 0.0, 0.0);
  Pose2D p;
  gp.project(v, m, true, 0.0, 2.0 * kDeg, 0.0, &p);
  const std::uint64_t a0 = orchard_perception::test::allocationCount();
  const ScanView out = gp.project(v, m, true, 0.01, 2.0 * kDeg, 0.0, &p);
  EXPECT_EQ(orchard_perception::test::allocationCount(), a0);
  EXPECT_TRUE(std::isnan(out.ranges[3]));
  EXPECT_EQ(out.ranges[4], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(out.ranges[5], 0.01f);
}
