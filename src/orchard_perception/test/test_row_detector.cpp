/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Core tests on synthetic orchard scans (seeded). The tolerances asserted here
// are the ones stated in README.md.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "orchard_perception/line_finder.h"
#include "orchard_perception/row_detector.h"
#include "orchard_perception/scan_rasterizer.h"
#include "synthetic_orchard.h"
#include "test_util.h"

using namespace orchard_perception;  // NOLINT
namespace syn = orchard_perception::synthetic;

namespace
{
const double kDeg = M_PI / 180.0;

// Stated tolerances (README "Accuracy").
const double kCleanLateral = 0.02;  // m
const double kCleanHeading = 0.5 * kDeg;
const double kEndOfRowTol = 0.35;  // m
const double kObstacleTol = 0.15;  // m

using syn::Scan;

RowDetectorConfig configFor(HoughMethod m)
{
  RowDetectorConfig c;
  c.finder.method = m;
  return c;
}

class BothMethods : public ::testing::TestWithParam<HoughMethod>
{
};

std::string methodName(const ::testing::TestParamInfo<HoughMethod>& info)
{
  return info.param == HoughMethod::Grid ? "grid" : "polar";
}

// True when some beam reads closer than range_min: the clutter generator can
// put a weed against the scanner window, which then cannot range it.
bool touchesScanner(const Scan& s)
{
  for (float d : s.ranges)
    if (d < s.view.range_min)
      return true;
  return false;
}

}  // namespace

TEST(ScanRasterizer, SkipsInvalidAndDropsOutOfGrid)
{
  GridConfig g;
  g.cell_size = 0.1;
  g.x_min = 0.0;
  g.x_max = 5.0;
  g.y_min = -2.0;
  g.y_max = 2.0;
  ScanRasterizer ras(g);
  EXPECT_EQ(ras.rows(), 40);
  EXPECT_EQ(ras.cols(), 50);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Beams every 90 deg from -90 deg, laser at x = 1.02 in the reference frame.
  std::vector<float> r = { 1.55f, 2.0f, nan, inf, -inf, 30.0f, 0.01f };
  ScanView v;
  v.ranges = r.data();
  v.count = r.size();
  v.angle_min = -M_PI_2;
  v.angle_increment = M_PI_2;
  v.range_min = 0.05;
  v.range_max = 80.0;
  const cv::Mat& grid = ras.rasterize(v, Pose2D{ 1.02, 0.0, 0.0 });
  const uchar* data = grid.data;
  // Returns: (1.02, -1.55) and (3.02, 0) in the grid, 30 m ahead (beam 5, 360 deg) out of it;
  // NaN, +-Inf and the return below range_min skipped.
  EXPECT_EQ(ras.points().size(), 3u);
  EXPECT_EQ(ras.inGridCount(), 2u);
  EXPECT_EQ(cv::countNonZero(grid), 2);
  // (3.02, 0): col 30, row 20 (y = 0 is the lower edge of row 19, so it falls in row 20).
  EXPECT_EQ(grid.at<uchar>(20, 30), 255);
  // (1.02, -1.55): col 10, row floor((2 + 1.55) / 0.1) = 35.
  EXPECT_EQ(grid.at<uchar>(35, 10), 255);
  // The grid buffer is reused.
  ras.rasterize(v, Pose2D{ 1.02, 0.0, 0.0 });
  EXPECT_EQ(ras.grid().data, data);
  // Cell centres map back to metres.
  EXPECT_NEAR(ras.cellCentreX(30), 3.05, 1e-9);
  EXPECT_NEAR(ras.cellCentreY(20), -0.05, 1e-9);
}

TEST(ScanRasterizer, RejectsBadConfig)
{
  GridConfig g;
  g.cell_size = 0.0;
  EXPECT_THROW(ScanRasterizer r(g), std::invalid_argument);
  g.cell_size = 0.1;
  g.x_max = g.x_min;
  EXPECT_THROW(ScanRasterizer r(g), std::invalid_argument);
}

// The paper's check line (r = 6.06, theta = 40 deg, i.e. y = -1.19 x + 9.4) found by
// both Hough forms in a scan of a wall along it, through the line conversion helpers.
TEST_P(BothMethods, FindsPaperCheckLine)
{
  const NormalLine truth{ 6.06, 40.0 * kDeg };
  double m = 0.0;
  double c = 0.0;
  ASSERT_TRUE(toSlopeIntercept(truth, &m, &c));
  // A flat wall along the line, scanned by a laser at the origin.
  std::vector<float> ranges(361);
  ScanView v;
  v.angle_min = -M_PI_2;
  v.angle_increment = 0.5 * kDeg;
  v.range_max = 80.0;
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    const double a = v.angle_min + i * v.angle_increment;
    const double denom = std::cos(a - truth.theta);
    ranges[i] = denom > 1e-3 ? static_cast<float>(truth.r / denom) : std::numeric_limits<float>::infinity();
  }
  v.ranges = ranges.data();
  v.count = ranges.size();
  LineFinderConfig fc;
  fc.method = GetParam();
  fc.grid.x_min = -2.0;
  fc.grid.x_max = 12.0;
  fc.grid.y_min = -2.0;
  fc.grid.y_max = 12.0;
  fc.grid.cell_size = 0.05;
  fc.direction_range = M_PI_2;  // all directions, as a wall tool would search
  LineFinder finder(fc);
  const std::vector<Line>& lines = finder.findRefinedLines(v, Pose2D(), RefineConfig());
  ASSERT_FALSE(lines.empty());
  const NormalLine found = toNormalForm(lines.front());
  EXPECT_NEAR(found.r, 6.06, 0.01);
  EXPECT_NEAR(found.theta, 40.0 * kDeg, 0.2 * kDeg);
  double fm = 0.0;
  double fcpt = 0.0;
  ASSERT_TRUE(toSlopeIntercept(found, &fm, &fcpt));
  EXPECT_NEAR(fm, -1.19, 0.01);
  EXPECT_NEAR(fcpt, 9.4, 0.05);
}

// Clean rows across offsets, headings, widths and resolutions.
TEST_P(BothMethods, CleanRowsWithinTwoCentimetresAndHalfDegree)
{
  std::mt19937 rng(11);
  double worst_lat = 0.0;
  double worst_head = 0.0;
  double worst_fine = 0.0;
  int n = 0;
  for (double res : { 1.0, 0.5, 0.25 })
    for (double w : { 2.5, 3.0, 4.0, 5.0 })
      for (double off : { -0.5, -0.25, 0.0, 0.25, 0.5 })
        for (double hd : { -15.0, -7.5, 0.0, 7.5, 15.0 })
        {
          RowDetectorConfig c = configFor(GetParam());
          c.expected_row_width = 0.0;  // nothing known: the first pair is taken as it is
          RowDetector det(c);
          syn::LaneParams lp;
          lp.lateral = off;
          lp.heading = hd * kDeg;
          lp.row_width = w;
          syn::ScanParams sp;
          sp.resolution = res * kDeg;
          Scan s;
          syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
          const RowEstimateResult& r = det.detect(s.view, sp.laser);
          ++n;
          ASSERT_TRUE(r.valid) << "res " << res << " w " << w << " off " << off << " hd " << hd << ": " << r.failure;
          EXPECT_TRUE(r.left_valid && r.right_valid);
          const double el = r.lateral_error - off;
          const double eh = r.heading_error - lp.heading;
          EXPECT_LE(std::fabs(el), kCleanLateral) << "res " << res << " w " << w << " off " << off << " hd " << hd;
          EXPECT_LE(std::fabs(eh), kCleanHeading) << "res " << res << " w " << w << " off " << off << " hd " << hd;
          // The scan sees the trunks' faces, so the width is short by about a trunk diameter.
          EXPECT_NEAR(r.row_width, w - 2.0 * lp.trunk_radius, 0.1);
          EXPECT_NEAR(r.left_distance, off + 0.5 * w - lp.trunk_radius, 0.08);
          EXPECT_NEAR(r.right_distance, 0.5 * w - off - lp.trunk_radius, 0.08);
          EXPECT_GT(r.confidence, 0.3);
          EXPECT_LE(r.confidence, 1.0);
          EXPECT_TRUE(std::isinf(r.end_of_row_distance));
          EXPECT_TRUE(std::isinf(r.obstacle_distance));
          EXPECT_TRUE(std::isinf(r.unknown_distance));
          EXPECT_EQ(r.unknown_beams, 0);
          worst_lat = std::max(worst_lat, std::fabs(el));
          worst_head = std::max(worst_head, std::fabs(eh));
          if (res < 0.75)
            worst_fine = std::max(worst_fine, std::fabs(el));
        }
  std::printf("[ clean %s ] %d scans: worst lateral %.4f m (%.4f m at 0.5/0.25 deg), worst heading %.3f deg\n",
              GetParam() == HoughMethod::Grid ? "grid" : "polar", n, worst_lat, worst_fine, worst_head / kDeg);
}

// Realistic lanes: sigma = 2.5 cm range noise, 3 cm trunk jitter, 15 % of the
// trees missing, 12 clutter returns (weeds) in the lane, plus per scenario
// canopies and one row out of view. Runs of scans so the width is learned.
struct Scenario
{
  const char* name;
  double canopy_prob;  // chance a tree shows a canopy circle (r = 0.3 m)
  bool drop_row;       // after 3 scans, one row is out of view
  // Stated tolerances: RMS and 95th percentile of the errors, and the share of
  // gross errors (|lateral| > 0.15 m or |heading| > 3 deg) an AR filter must ride out.
  double lateral_rms;  // m
  double lateral_p95;  // m
  double heading_rms;  // rad
  double heading_p95;  // rad
  double gross_share;
};

const Scenario kScenarios[] = {
  { "noise_jitter_gaps_clutter", 0.0, false, 0.05, 0.06, 0.3 * kDeg, 0.6 * kDeg, 0.02 },
  { "full_canopies", 1.0, false, 0.06, 0.10, 0.6 * kDeg, 1.0 * kDeg, 0.03 },
  { "partial_canopies", 0.25, false, 0.10, 0.18, 1.8 * kDeg, 2.0 * kDeg, 0.08 },
  { "one_row_absent", 0.0, true, 0.06, 0.08, 0.7 * kDeg, 1.0 * kDeg, 0.02 },
};

class Realistic : public ::testing::TestWithParam<std::tuple<HoughMethod, int>>
{
};

// A scan of straight rows along x at lateral offsets ys (m): trunks 0.09 m in
// radius 1 m apart from 0 to 20 m, 3 cm position jitter.
void castRows(std::initializer_list<double> ys, const syn::ScanParams& sp, std::mt19937* rng, Scan* s)
{
  std::normal_distribution<double> j(0.0, 0.03);
  std::vector<syn::Circle> circles;
  for (double y : ys)
    for (double x = 0.0; x < 20.0; x += 1.0)
      circles.push_back({ x + j(*rng), y + j(*rng), 0.09 });
  syn::castScan(circles, sp, rng, &s->ranges, &s->view);
}

double percentile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

TEST_P(Realistic, WithinStatedTolerances)
{
  const HoughMethod method = std::get<0>(GetParam());
  const Scenario& sc = kScenarios[std::get<1>(GetParam())];
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> off_d(-0.5, 0.5);
  std::uniform_real_distribution<double> hd_d(-15.0 * kDeg, 15.0 * kDeg);
  std::uniform_real_distribution<double> w_d(2.5, 5.0);
  std::vector<double> lat;
  std::vector<double> head;
  int n = 0;
  int invalid = 0;
  int gross = 0;
  int touching = 0;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (int lane = 0; lane < 10; ++lane)
    {
      RowDetector det(configFor(method));
      const double w = w_d(rng);
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      for (int k = 0; k < 6; ++k)
      {
        syn::LaneParams lp;
        lp.lateral = off_d(rng);
        lp.heading = hd_d(rng);
        lp.row_width = w;
        lp.jitter = 0.03;
        lp.missing_prob = 0.15;
        lp.clutter = 12;
        lp.canopy_prob = sc.canopy_prob;
        lp.canopy_radius = 0.3;
        const bool drop = sc.drop_row && k >= 3;
        if (drop)
        {
          lp.left_row = (k % 2) == 0;
          lp.right_row = !lp.left_row;
        }
        Scan s;
        syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
        const RowEstimateResult& r = det.detect(s.view, sp.laser);
        ++n;
        if (!r.valid)
        {
          ++invalid;
          continue;
        }
        // Unreadable beams only where a weed touches the scanner.
        if (touchesScanner(s))
          ++touching;
        else
          EXPECT_EQ(r.unknown_beams, 0);
        const double el = r.lateral_error - lp.lateral;
        const double eh = r.heading_error - lp.heading;
        if (std::fabs(el) > 0.15 || std::fabs(eh) > 3.0 * kDeg)
        {
          ++gross;
          std::printf(
              "  gross: res %.2f lane %d scan %d width %.2f truth (%.3f m, %.2f deg) got (%.3f m, %.2f deg) "
              "L%d (%.3f m, %.2f deg) R%d (%.3f m, %.2f deg) w %.2f\n",
              res, lane, k, w, lp.lateral, lp.heading / kDeg, r.lateral_error, r.heading_error / kDeg, r.left_valid,
              r.left_line.offset, r.left_line.angle / kDeg, r.right_valid, r.right_line.offset,
              r.right_line.angle / kDeg, r.row_width);
        }
        lat.push_back(std::fabs(el));
        head.push_back(std::fabs(eh));
      }
    }
  }
  ASSERT_FALSE(lat.empty());
  double sl = 0.0;
  double sh = 0.0;
  for (std::size_t i = 0; i < lat.size(); ++i)
  {
    sl += lat[i] * lat[i];
    sh += head[i] * head[i];
  }
  const double rms_lat = std::sqrt(sl / lat.size());
  const double rms_head = std::sqrt(sh / head.size());
  const double p95_lat = percentile(lat, 0.95);
  const double p95_head = percentile(head, 0.95);
  const double gross_share = static_cast<double>(gross) / n;
  std::printf(
      "[ %s %s ] %d scans, %d invalid, %d gross: lateral rms %.4f p95 %.4f max %.4f m; heading rms %.3f p95 "
      "%.3f max %.3f deg; %d valid with a weed against the scanner\n",
      sc.name, houghMethodName(method).c_str(), n, invalid, gross, rms_lat, p95_lat, percentile(lat, 1.0),
      rms_head / kDeg, p95_head / kDeg, percentile(head, 1.0) / kDeg, touching);
  EXPECT_LE(static_cast<double>(invalid) / n, 0.05);
  EXPECT_LE(rms_lat, sc.lateral_rms);
  EXPECT_LE(p95_lat, sc.lateral_p95);
  EXPECT_LE(rms_head, sc.heading_rms);
  EXPECT_LE(p95_head, sc.heading_p95);
  EXPECT_LE(gross_share, sc.gross_share);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Realistic,
                         ::testing::Combine(::testing::Values(HoughMethod::Grid, HoughMethod::Polar),
                                            ::testing::Range(0, 4)),
                         [](const ::testing::TestParamInfo<std::tuple<HoughMethod, int>>& info)
                         {
                           return std::string(std::get<0>(info.param) == HoughMethod::Grid ? "grid_" : "polar_") +
                                  kScenarios[std::get<1>(info.param)].name;
                         });

TEST_P(BothMethods, RowEndDetectedAtTheLastTree)
{
  std::mt19937 rng(5);
  for (double end : { 4.0, 6.0, 8.0 })
  {
    RowDetector det(configFor(GetParam()));
    syn::LaneParams lp;
    lp.lateral = 0.2;
    lp.heading = 3.0 * kDeg;
    lp.along_end = end;
    syn::ScanParams sp;
    sp.resolution = 0.5 * kDeg;
    sp.noise = 0.025;
    Scan s;
    syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, sp.laser);
    ASSERT_TRUE(r.valid) << r.failure;
    EXPECT_NEAR(r.end_of_row_distance, end, kEndOfRowTol) << "end " << end;
  }
  // Rows running past the view: +Inf.
  RowDetector det(configFor(GetParam()));
  syn::LaneParams lp;
  syn::ScanParams sp;
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  const RowEstimateResult& r = det.detect(s.view, sp.laser);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(std::isinf(r.end_of_row_distance) && r.end_of_row_distance > 0.0);
}

TEST_P(BothMethods, SparseRowWhoseNextTreeIsBeyondTheViewHasNotEnded)
{
  // Trees 2.4 m apart: the last one in view (10.4 m) stands 1.6 m short of
  // the view's end (12 m), more than end_of_row_margin, and the next one
  // (12.8 m) is just beyond it. The rows go on; where they do end, that is seen.
  std::mt19937 rng(23);
  syn::LaneParams lp;
  lp.tree_spacing = 2.4;
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  RowDetector det(configFor(GetParam()));
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  const RowEstimateResult& r = det.detect(s.view, sp.laser);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_TRUE(std::isinf(r.end_of_row_distance) && r.end_of_row_distance > 0.0) << r.end_of_row_distance;
  // 2.2 m apart, the last at 9.2 m: 2.8 m short of the view's end
  lp.tree_spacing = 2.2;
  lp.along_end = 9.2;
  RowDetector ended(configFor(GetParam()));
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  const RowEstimateResult& e = ended.detect(s.view, sp.laser);
  ASSERT_TRUE(e.valid) << e.failure;
  EXPECT_NEAR(e.end_of_row_distance, 9.2, kEndOfRowTol);
}

TEST_P(BothMethods, ObstacleInTheLaneAtTheRightDistance)
{
  std::mt19937 rng(9);
  for (double along : { 4.0, 7.0, 10.0 })
  {
    RowDetector det(configFor(GetParam()));
    syn::LaneParams lp;
    lp.lateral = -0.3;
    lp.heading = -4.0 * kDeg;
    lp.clutter = 1;  // one obstacle: the clutter generator with a large radius
    lp.clutter_radius = 0.3;
    lp.clutter_along_max = along + 1e-9;
    syn::ScanParams sp;
    sp.resolution = 1.0 * kDeg;
    sp.noise = 0.025;
    // Place it on the centreline at `along` instead of at random.
    std::vector<syn::Circle> circles = syn::makeLane(
        [&]
        {
          syn::LaneParams q = lp;
          q.clutter = 0;
          return q;
        }(),
        &rng);
    double dx, dy, nx, ny;
    syn::laneAxes(lp.heading, &dx, &dy, &nx, &ny);
    circles.push_back({ along * dx + lp.lateral * nx, along * dy + lp.lateral * ny, 0.3 });
    Scan s;
    syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, sp.laser);
    ASSERT_TRUE(r.valid) << r.failure;
    // The scan sees the obstacle's near face, 0.3 m before its centre.
    EXPECT_NEAR(r.obstacle_distance, along - 0.3, kObstacleTol) << "along " << along;
    EXPECT_TRUE(std::isinf(r.end_of_row_distance));
  }
}

TEST_P(BothMethods, BadScansGiveInvalidAndNeverThrow)
{
  RowDetector det(configFor(GetParam()));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  ScanView v;
  v.angle_min = -M_PI_2;
  v.angle_increment = kDeg;
  v.range_max = 80.0;
  const Pose2D mount{ 1.8, 0.0, 0.0 };

  // Empty.
  EXPECT_NO_THROW(det.detect(v, mount));
  EXPECT_FALSE(det.detect(v, mount).valid);
  EXPECT_FALSE(det.detect(v, mount).failure.empty());

  std::vector<float> r(181, nan);
  v.ranges = r.data();
  v.count = r.size();
  EXPECT_FALSE(det.detect(v, mount).valid);  // all NaN
  std::fill(r.begin(), r.end(), inf);
  EXPECT_FALSE(det.detect(v, mount).valid);  // all +Inf
  std::fill(r.begin(), r.end(), -inf);
  EXPECT_FALSE(det.detect(v, mount).valid);
  std::fill(r.begin(), r.end(), -1.0f);
  EXPECT_FALSE(det.detect(v, mount).valid);  // negative ranges
  std::fill(r.begin(), r.end(), 0.0f);
  v.range_min = 0.05;
  EXPECT_FALSE(det.detect(v, mount).valid);  // below range_min
  // Short scans.
  std::vector<float> shortr = { 1.5f, 2.0f, 1.5f };
  v.ranges = shortr.data();
  v.count = shortr.size();
  EXPECT_FALSE(det.detect(v, mount).valid);
  v.count = 1;
  EXPECT_FALSE(det.detect(v, mount).valid);
  // Bad geometry.
  std::mt19937 rng(1);
  syn::LaneParams lp;
  syn::ScanParams sp;
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  ScanView bad = s.view;
  bad.angle_increment = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(det.detect(bad, mount).valid);
  bad.angle_increment = 0.0;
  EXPECT_FALSE(det.detect(bad, mount).valid);
  EXPECT_FALSE(det.detect(s.view, Pose2D{ nan, 0.0, 0.0 }).valid);
  // Half the beams NaN/Inf: still fine (REP 117 values are just skipped).
  for (std::size_t i = 0; i < s.ranges.size(); i += 2)
    s.ranges[i] = (i % 4 == 0) ? nan : inf;
  const RowEstimateResult& ok = det.detect(s.view, sp.laser);
  EXPECT_TRUE(ok.valid) << ok.failure;
  EXPECT_NEAR(ok.lateral_error, 0.0, 0.05);
  // No two of those NaN beams are neighbours: dropouts, the lane is clear.
  EXPECT_TRUE(std::isinf(ok.obstacle_distance) && ok.obstacle_distance > 0.0) << ok.obstacle_distance;
  EXPECT_EQ(ok.unknown_beams, 0);
  // Invalid outputs carry NaN errors.
  std::vector<float> nothing(181, inf);
  v.ranges = nothing.data();
  v.count = nothing.size();
  const RowEstimateResult& no = det.detect(v, mount);
  EXPECT_FALSE(no.valid);
  EXPECT_TRUE(std::isnan(no.lateral_error) && std::isnan(no.heading_error));
  EXPECT_EQ(no.confidence, 0.0);
  // No corridor without rows: the obstacle distance is unknown, never "clear" (+Inf).
  EXPECT_TRUE(std::isnan(no.obstacle_distance));
  EXPECT_TRUE(std::isnan(no.unknown_distance));
}

TEST_P(BothMethods, LearnsWidthAndInfersCentrelineFromOneRow)
{
  std::mt19937 rng(31);
  RowDetectorConfig c = configFor(GetParam());
  c.expected_row_width = 0.0;
  RowDetector det(c);
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  syn::LaneParams lp;
  lp.row_width = 4.2;
  lp.lateral = 0.3;
  Scan s;
  // One row before any width is known: no estimate.
  lp.right_row = false;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  EXPECT_FALSE(det.detect(s.view, sp.laser).valid);
  EXPECT_TRUE(std::isnan(det.learnedRowWidth()));
  // Both rows: learned.
  lp.right_row = true;
  for (int i = 0; i < 5; ++i)
  {
    syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
    ASSERT_TRUE(det.detect(s.view, sp.laser).valid);
  }
  EXPECT_NEAR(det.learnedRowWidth(), 4.2 - 0.16, 0.1);
  // Left row only, then right row only.
  for (int side = 0; side < 2; ++side)
  {
    lp.left_row = side == 0;
    lp.right_row = side == 1;
    lp.lateral = side == 0 ? -0.2 : 0.4;
    syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, sp.laser);
    ASSERT_TRUE(r.valid) << r.failure;
    EXPECT_EQ(r.left_valid, side == 0);
    EXPECT_EQ(r.right_valid, side == 1);
    EXPECT_NEAR(r.lateral_error, lp.lateral, 0.05);
    EXPECT_NEAR(r.row_width, det.learnedRowWidth(), 1e-9);
    EXPECT_LE(r.confidence, 0.5);
    EXPECT_TRUE(side == 0 ? std::isnan(r.right_distance) : std::isnan(r.left_distance));
  }
}

// Neighbouring lanes' rows are in view: the pair that matches the learned width is chosen.
TEST_P(BothMethods, RejectsPairsInconsistentWithLearnedWidth)
{
  std::mt19937 rng(41);
  RowDetector det(configFor(GetParam()));
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  const double w = 3.0;
  for (int k = 0; k < 8; ++k)
  {
    syn::LaneParams lp;
    lp.row_width = w;
    lp.lateral = k < 2 ? 0.0 : -0.4 + 0.1 * k;
    std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
    if (k >= 2)
    {
      // Outer rows of the next lanes, denser than ours (more votes).
      for (double y : { lp.lateral + 1.5 * w, lp.lateral - 1.5 * w })
        for (double x = -4.0; x < 40.0; x += 0.5)
          circles.push_back({ x, y, 0.1 });
      // Remove the inner right row near the vehicle to make it weaker.
    }
    Scan s;
    syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, sp.laser);
    ASSERT_TRUE(r.valid) << r.failure;
    EXPECT_NEAR(r.lateral_error, lp.lateral, 0.05) << "scan " << k;
    EXPECT_NEAR(r.row_width, w - 0.16, 0.15) << "scan " << k;
  }
}

// A width learned over two lanes (the middle row hidden, as on a headland
// turn) does not hold once the middle row is seen: a pair with a row between
// its rows spans two lanes, and the nearest rows are taken.
TEST_P(BothMethods, PairWithARowBetweenIsNotALane)
{
  std::mt19937 rng(43);
  RowDetectorConfig c = configFor(GetParam());
  RowDetector det(c);
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  auto row = [](double y, std::vector<syn::Circle>* out)
  {
    for (double x = -4.0; x < 40.0; x += 1.0)
      out->push_back({ x, y, 0.1 });
  };
  for (int k = 0; k < 10; ++k)
  {
    std::vector<syn::Circle> circles;
    row(-1.5, &circles);
    row(4.5, &circles);
    Scan s;
    syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
    ASSERT_TRUE(det.detect(s.view, sp.laser).valid);
  }
  ASSERT_NEAR(det.learnedRowWidth(), 6.0 - 0.2, 0.2);
  int scans = 0;
  double lateral = NAN;
  for (; scans < c.relearn_after + 10; ++scans)
  {
    std::vector<syn::Circle> circles;
    row(-1.5, &circles);
    row(1.5, &circles);
    row(4.5, &circles);
    Scan s;
    syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, sp.laser);
    // never the two-lane pair
    if (r.valid && r.left_valid && r.right_valid)
      EXPECT_LT(r.row_width, 4.0) << "scan " << scans;
    if (r.valid && r.left_valid && r.right_valid && std::fabs(r.lateral_error) < 0.1)
    {
      lateral = r.lateral_error;
      break;
    }
  }
  EXPECT_NEAR(lateral, 0.0, 0.1);
  EXPECT_LE(scans, c.relearn_after + 5);
  EXPECT_NEAR(det.learnedRowWidth(), 3.0 - 0.2, 0.2);
}

// A width learned over two lanes on the headland (the middle row hidden)
// places the lone row of the lane entered half that width away, where the
// last estimate was: the single row agrees with it scan after scan while the
// lane's own pair, off the learned width, is turned down. A lone row is not
// placed by a width whose lane holds a seen row: no estimate, until the pairs
// have discredited the width and the lane's pair is taken. Over 30 seeds:
// never a lone-row estimate off the lane, and back on the lane within a few
// of the gate's holds of a changed geometry (the old code stayed on the
// two-lane width for all 150 scans of every seed).
TEST_P(BothMethods, DiscreditedWidthDoesNotHoldALoneRowAgainstThePair)
{
  const RowDetectorConfig c = configFor(GetParam());
  syn::ScanParams sp;
  sp.noise = 0.025;
  const int limit = 150;
  std::vector<double> recovered;
  for (unsigned seed = 1; seed <= 30; ++seed)
  {
    std::mt19937 rng(seed);
    RowDetector det(c);
    double stamp = 0.0;
    for (int k = 0; k < 10; ++k, stamp += 1.0 / 75.0)
    {
      Scan s;
      castRows({ -1.5, 4.5 }, sp, &rng, &s);
      ASSERT_TRUE(det.detect(s.view, sp.laser, stamp).valid);
    }
    ASSERT_NEAR(det.learnedRowWidth(), 6.0 - 0.18, 0.2) << "seed " << seed;
    // The lane entered, its rows and the neighbours' in view.
    int scans = 0;
    for (; scans < limit; ++scans, stamp += 1.0 / 75.0)
    {
      Scan s;
      castRows({ -4.5, -1.5, 1.5, 4.5 }, sp, &rng, &s);
      const RowEstimateResult& r = det.detect(s.view, sp.laser, stamp);
      if (r.valid && !(r.left_valid && r.right_valid))
        EXPECT_LT(std::fabs(r.lateral_error), 0.3) << "seed " << seed << " scan " << scans << ": a lone row "
                                                   << "placed by the two-lane width";
      if (r.valid && r.left_valid && r.right_valid && std::fabs(r.lateral_error) < 0.1)
        break;
    }
    EXPECT_LT(scans, limit) << "seed " << seed << ": still on the two-lane width";
    if (scans < limit)
      EXPECT_NEAR(det.learnedRowWidth(), 3.0 - 0.18, 0.2) << "seed " << seed;
    recovered.push_back(scans);
  }
  std::printf("back on the lane after %.0f scans (median), %.0f (max) over 30 seeds\n", percentile(recovered, 0.5),
              percentile(recovered, 1.0));
  // the scan that finds the width spanning a row, then the gate's hold of the changed geometry (a few times over)
  EXPECT_LE(percentile(recovered, 1.0), 4 * c.consistency_reject_limit);
}

// The control case of the rule above: a learned width that is right, the
// left row missing over the whole view (a gap) and the next lane's row seen
// through it. The lone right row's lane holds no seen row, so it still gives
// the estimate, scan after scan, on the lane.
TEST_P(BothMethods, LoneRowBesideAGapWithTheNextLanesRowInViewStillGivesTheEstimate)
{
  const RowDetectorConfig c = configFor(GetParam());
  syn::ScanParams sp;
  sp.noise = 0.025;
  int valid = 0;
  int scans = 0;
  for (unsigned seed = 1; seed <= 10; ++seed)
  {
    std::mt19937 rng(seed);
    RowDetector det(c);
    double stamp = 0.0;
    // the lane and the next one's row: the width settles on the lane's
    for (int k = 0; k < 20; ++k, stamp += 1.0 / 75.0)
    {
      Scan s;
      castRows({ -1.5, 1.5, 4.5 }, sp, &rng, &s);
      det.detect(s.view, sp.laser, stamp);
    }
    ASSERT_NEAR(det.learnedRowWidth(), 3.0 - 0.18, 0.2) << "seed " << seed;
    for (int k = 0; k < 20; ++k, stamp += 1.0 / 75.0, ++scans)
    {
      Scan s;
      castRows({ -1.5, 4.5 }, sp, &rng, &s);
      const RowEstimateResult& r = det.detect(s.view, sp.laser, stamp);
      if (!r.valid)
        continue;
      ++valid;
      EXPECT_LT(std::fabs(r.lateral_error), 0.15) << "seed " << seed << " scan " << k;
    }
  }
  EXPECT_GE(valid, scans * 9 / 10);
}

TEST_P(BothMethods, MountTransformIsApplied)
{
  std::mt19937 rng(3);
  for (const Pose2D& mount : { Pose2D{ 2.57, -0.056, 2.8 * kDeg }, Pose2D{ 0.5, 0.3, -5.0 * kDeg } })
  {
    RowDetector det(configFor(GetParam()));
    syn::LaneParams lp;
    lp.lateral = 0.25;
    lp.heading = -6.0 * kDeg;
    syn::ScanParams sp;
    sp.resolution = 0.5 * kDeg;
    sp.laser = mount;
    Scan s;
    syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
    const RowEstimateResult& r = det.detect(s.view, mount);
    ASSERT_TRUE(r.valid) << r.failure;
    EXPECT_NEAR(r.lateral_error, lp.lateral, kCleanLateral);
    EXPECT_NEAR(r.heading_error, lp.heading, kCleanHeading);
  }
}

// The polar form votes correctly on its own: its unrefined best lines are the rows.
TEST(LineFinder, PolarAndGridHoughPeaksAgreeWithTruth)
{
  std::mt19937 rng(8);
  syn::LaneParams lp;
  lp.lateral = 0.4;
  lp.heading = 10.0 * kDeg;
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.laser = Pose2D{ 2.0, 0.1, 3.0 * kDeg };
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  for (HoughMethod m : { HoughMethod::Grid, HoughMethod::Polar })
  {
    LineFinderConfig fc;
    fc.method = m;
    LineFinder f(fc);
    const std::vector<Line>& lines = f.findLines(s.view, sp.laser);
    ASSERT_GE(lines.size(), 2u);
    bool left = false;
    bool right = false;
    for (std::size_t i = 0; i < 2; ++i)
    {
      const Line& l = lines[i];
      EXPECT_NEAR(l.angle, lp.heading, 1.5 * kDeg) << houghMethodName(m);
      const double want_left = lp.lateral + 1.5 - lp.trunk_radius;
      const double want_right = lp.lateral - 1.5 + lp.trunk_radius;
      if (std::fabs(l.offset - want_left) < 0.15)
        left = true;
      if (std::fabs(l.offset - want_right) < 0.15)
        right = true;
    }
    EXPECT_TRUE(left && right) << houghMethodName(m);
  }
  HoughMethod parsed;
  EXPECT_TRUE(parseHoughMethod("polar_hough", &parsed));
  EXPECT_EQ(parsed, HoughMethod::Polar);
  EXPECT_FALSE(parseHoughMethod("hough", &parsed));
}

// Weeds (radius 2-4 cm) anywhere in the corridor 0.5-10 m ahead of the scanner
// are never obstacles, at any resolution, however many beams hit them.
TEST_P(BothMethods, WeedsAreNotObstacles)
{
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> rad_d(0.02, 0.04);
  std::uniform_real_distribution<double> ahead_d(0.5, 10.0);
  std::uniform_real_distribution<double> across_d(-0.9, 0.9);
  int scans = 0;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (int k = 0; k < 20; ++k)
    {
      RowDetector det(configFor(GetParam()));
      syn::LaneParams lp;
      lp.lateral = 0.1;
      lp.heading = 2.0 * kDeg;
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
      double dx, dy, nx, ny;
      syn::laneAxes(lp.heading, &dx, &dy, &nx, &ny);
      // The first scans put one weed close (0.5-1.5 m), where many beams hit it.
      const int weeds = 1 + k % 4;
      for (int i = 0; i < weeds; ++i)
      {
        const double t = sp.laser.x + (k < 5 && i == 0 ? 0.5 + 0.2 * k : ahead_d(rng));
        const double o = lp.lateral + across_d(rng);
        circles.push_back({ t * dx + o * nx, t * dy + o * ny, rad_d(rng) });
      }
      Scan s;
      syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      ++scans;
      EXPECT_TRUE(std::isinf(r.obstacle_distance) && r.obstacle_distance > 0.0)
          << "res " << res << " scan " << k << ": obstacle at " << r.obstacle_distance;
      EXPECT_TRUE(std::isinf(r.unknown_distance));
    }
  }
  EXPECT_EQ(scans, 60);
}

// Rows of wide crowns (0.6-0.95 m radius, 2.5 m apart, a 4.4 m lane): the
// row lines are fitted through the crowns' faces, which bulge past them into
// the lane; a bulge is row, not obstacle (corridor_margin_rms). A post in the
// middle of the same lanes still is one. Before the row lines' RMS widened
// the inset, 14-19 of these 60 scans had an obstacle 3-6 m ahead.
TEST_P(BothMethods, WideCrownsAreNotObstacles)
{
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> crown_d(0.6, 0.95);
  std::uniform_real_distribution<double> off_d(-0.3, 0.3);
  std::uniform_real_distribution<double> hd_d(-3.0 * kDeg, 3.0 * kDeg);
  int scans = 0;
  int false_obstacles = 0;
  int posts_seen = 0;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (int k = 0; k < 20; ++k)
    {
      RowDetectorConfig c = configFor(GetParam());
      c.vehicle_front = syn::ScanParams().laser.x + 0.3;
      c.vehicle_half_width = 0.8;
      c.vehicle_turn_radius = 3.0;
      RowDetector det(c);
      syn::LaneParams lp;
      lp.row_width = 4.4 + 2.0 * 0.12;
      lp.tree_spacing = 2.5;
      lp.trunk_radius = 0.12;
      lp.jitter = 0.1;
      lp.canopy_prob = 1.0;
      lp.canopy_radius = crown_d(rng);
      lp.lateral = off_d(rng);
      lp.heading = hd_d(rng);
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
      Scan s;
      syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      ++scans;
      // Far beyond the 12 m the rows are fitted over, their lines are
      // extrapolated: a crown 30 m ahead may stand inside them; it is seen
      // again from nearer.
      if (std::isfinite(r.obstacle_distance))
      {
        ++false_obstacles;
        EXPECT_GT(r.obstacle_distance, 15.0) << "res " << res << " lane " << k << " crown " << lp.canopy_radius;
      }
      // A post 0.25 m in radius on the centreline 6 m ahead (its near face 5.75 m).
      double dx, dy, nx, ny;
      syn::laneAxes(lp.heading, &dx, &dy, &nx, &ny);
      circles.push_back({ 6.0 * dx + lp.lateral * nx, 6.0 * dy + lp.lateral * ny, 0.25 });
      syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
      RowDetector det2(c);
      const RowEstimateResult& r2 = det2.detect(s.view, sp.laser);
      if (r2.valid && std::fabs(r2.obstacle_distance - (6.0 - 0.25)) < kObstacleTol)
        ++posts_seen;
    }
  }
  EXPECT_EQ(scans, 60);
  std::printf("wide crowns: %d false obstacles in %d scans (all beyond 15 m), posts seen %d of %d\n", false_obstacles,
              scans, posts_seen, scans);
  EXPECT_EQ(posts_seen, scans);
}

// A post or person (0.15 m radius) on the centreline 1.5, 5 and 10 m ahead of
// the scanner is found at its near face.
TEST_P(BothMethods, SmallObstacleAtTheRightDistanceAtEveryResolution)
{
  std::mt19937 rng(37);
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (double ahead : { 1.5, 5.0, 10.0 })
    {
      RowDetector det(configFor(GetParam()));
      syn::LaneParams lp;
      lp.lateral = -0.2;
      lp.heading = -3.0 * kDeg;
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
      double dx, dy, nx, ny;
      syn::laneAxes(lp.heading, &dx, &dy, &nx, &ny);
      const double along = sp.laser.x + ahead;
      circles.push_back({ along * dx + lp.lateral * nx, along * dy + lp.lateral * ny, 0.15 });
      Scan s;
      syn::castScan(circles, sp, &rng, &s.ranges, &s.view);
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      EXPECT_NEAR(r.obstacle_distance, along - 0.15, kObstacleTol) << "res " << res << " ahead " << ahead;
    }
  }
}

// The clutter of the realistic scenarios (12 weeds per lane, radius 2-4 cm)
// never raises an obstacle.
TEST_P(BothMethods, DenseClutterIsNotAnObstacle)
{
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> rad_d(0.02, 0.04);
  int raised = 0;
  int n = 0;
  int touching = 0;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    RowDetector det(configFor(GetParam()));
    for (int k = 0; k < 30; ++k)
    {
      syn::LaneParams lp;
      lp.lateral = 0.3 * std::sin(0.7 * k);
      lp.heading = 5.0 * kDeg * std::cos(0.5 * k);
      lp.jitter = 0.03;
      lp.missing_prob = 0.15;
      lp.clutter = 12;
      lp.clutter_radius = rad_d(rng);
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      Scan s;
      syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      if (!r.valid)
        continue;
      ++n;
      // A weed against the scanner window (closer than range_min) blinds it:
      // that corridor is unknown, rightly; no other scan may raise anything.
      if (touchesScanner(s))
      {
        ++touching;
        continue;
      }
      if (!std::isinf(r.obstacle_distance) || !std::isinf(r.unknown_distance))
        ++raised;
    }
  }
  std::printf("  %d valid scans, %d with a weed against the scanner\n", n, touching);
  EXPECT_GE(n, 85);
  EXPECT_EQ(raised, 0);
}

namespace
{
// One scan of a lane, stamped; optionally with a hedge-like spurious line.
struct SequenceScan
{
  double lateral;
  double heading;
  bool spurious;
};

Scan sequenceScan(const SequenceScan& q, std::mt19937* rng, const syn::ScanParams& sp)
{
  syn::LaneParams lp;
  lp.lateral = q.lateral;
  lp.heading = q.heading;
  lp.jitter = 0.02;
  std::vector<syn::Circle> circles = syn::makeLane(lp, rng);
  if (q.spurious)
  {
    // The right row in a gap of the view, and a dense line (a canopy edge)
    // 0.45 m inside the left row, turned 5 deg: it has more support than the
    // trunks, so a lone-row estimate from it is 0.45 m and 5 deg off.
    lp.right_row = false;
    circles = syn::makeLane(lp, rng);
    const double a = q.heading - 5.0 * kDeg;
    const double o = q.lateral + 0.5 * lp.row_width - 0.45;
    for (double t = 3.0; t <= 8.0; t += 0.12)
      circles.push_back({ t * std::cos(a) - o * std::sin(a), t * std::sin(a) + o * std::cos(a), 0.04 });
  }
  Scan s;
  syn::castScan(circles, sp, rng, &s.ranges, &s.view);
  return s;
}
}  // namespace

// A lone scan with a strong spurious line does not make the estimate jump:
// with the consistency check the estimate of that scan stays on the true lane
// (or is invalid); without it, the same scan jumps.
TEST_P(BothMethods, LoneSpuriousLineGivesNoJump)
{
  const double dt = 1.0 / 75.0;
  syn::ScanParams sp;
  sp.noise = 0.025;
  for (int gated = 0; gated < 2; ++gated)
  {
    RowDetectorConfig c = configFor(GetParam());
    if (!gated)
      c.consistency_reject_limit = 0;
    RowDetector det(c);
    std::mt19937 rng(43);
    double worst_lat = 0.0;
    double worst_head = 0.0;
    int valid = 0;
    for (int k = 0; k < 20; ++k)
    {
      const SequenceScan q{ 0.1 + 0.002 * k, 2.0 * kDeg, k == 8 };
      Scan s = sequenceScan(q, &rng, sp);
      const RowEstimateResult& r = det.detect(s.view, sp.laser, k * dt);
      if (!r.valid)
      {
        EXPECT_EQ(k, 8) << r.failure;
        continue;
      }
      ++valid;
      worst_lat = std::max(worst_lat, std::fabs(r.lateral_error - q.lateral));
      worst_head = std::max(worst_head, std::fabs(r.heading_error - q.heading));
    }
    std::printf("  consistency %s: %d valid, worst lateral %.3f m, heading %.2f deg\n", gated ? "on" : "off", valid,
                worst_lat, worst_head / kDeg);
    if (gated)
    {
      EXPECT_GE(valid, 19);
      EXPECT_LT(worst_lat, 0.1);
      EXPECT_LT(worst_head, 2.5 * kDeg);
    }
    else
    {
      // The scene does produce the jump when nothing holds it back.
      EXPECT_GT(worst_lat, 0.3);
      EXPECT_GT(worst_head, 4.0 * kDeg);
    }
  }
}

// A weak estimate (a lone row of a few trees, low confidence) between the
// confident ones does not become the reference, so the outlier right after it
// is still held back.
TEST_P(BothMethods, WeakEstimateDoesNotOpenTheGate)
{
  const double dt = 1.0 / 75.0;
  syn::ScanParams sp;
  sp.noise = 0.025;
  RowDetectorConfig c = configFor(GetParam());
  RowDetector det(c);
  std::mt19937 rng(53);
  double weak_conf = -1.0;
  for (int k = 0; k < 12; ++k)
  {
    const SequenceScan q{ 0.1, 2.0 * kDeg, k == 9 };
    Scan s;
    if (k == 8)
    {
      syn::LaneParams lp;
      lp.lateral = q.lateral;
      lp.heading = q.heading;
      lp.right_row = false;
      lp.along_start = 2.5;
      lp.along_end = 6.5;
      syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
    }
    else
    {
      s = sequenceScan(q, &rng, sp);
    }
    const RowEstimateResult& r = det.detect(s.view, sp.laser, k * dt);
    if (k == 8)
    {
      ASSERT_TRUE(r.valid) << r.failure;
      weak_conf = r.confidence;
    }
    if (!r.valid)
    {
      EXPECT_EQ(k, 9) << r.failure;
      continue;
    }
    EXPECT_NEAR(r.lateral_error, q.lateral, 0.1) << "scan " << k;
    EXPECT_NEAR(r.heading_error, q.heading, 2.5 * kDeg) << "scan " << k;
  }
  // The scene really is a weak one.
  EXPECT_LT(weak_conf, c.consistency_min_confidence);
}

// A real, lasting change of the lane geometry is followed within
// consistency_reject_limit scans (invalid meanwhile), and at once after a gap
// longer than consistency_max_age.
TEST_P(BothMethods, TrueStepChangeIsFollowedWithinLimit)
{
  const double dt = 1.0 / 75.0;
  syn::ScanParams sp;
  sp.noise = 0.025;
  RowDetectorConfig c = configFor(GetParam());
  RowDetector det(c);
  std::mt19937 rng(47);
  const int step = 10;
  int followed_at = -1;
  for (int k = 0; k < 25; ++k)
  {
    const SequenceScan q = k < step ? SequenceScan{ 0.0, 0.0, false } : SequenceScan{ 0.5, 6.0 * kDeg, false };
    Scan s = sequenceScan(q, &rng, sp);
    const RowEstimateResult& r = det.detect(s.view, sp.laser, k * dt);
    if (k < step)
    {
      ASSERT_TRUE(r.valid) << r.failure;
      continue;
    }
    if (!r.valid)
    {
      EXPECT_LT(followed_at, 0) << "invalid again at scan " << k << ": " << r.failure;
      continue;
    }
    EXPECT_NEAR(r.lateral_error, q.lateral, 0.05) << "scan " << k;
    EXPECT_NEAR(r.heading_error, q.heading, 1.0 * kDeg) << "scan " << k;
    if (followed_at < 0)
      followed_at = k;
  }
  ASSERT_GE(followed_at, step);
  EXPECT_LE(followed_at - step, c.consistency_reject_limit - 1);
  // Scans invalid before the change is accepted: a lone outlier is one of them.
  EXPECT_GE(followed_at - step, 1);

  // After a gap longer than the reference's age limit, a new geometry is taken at once.
  const SequenceScan q{ -0.4, -5.0 * kDeg, false };
  Scan s = sequenceScan(q, &rng, sp);
  const RowEstimateResult& r = det.detect(s.view, sp.laser, 25 * dt + c.consistency_max_age + 0.1);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_NEAR(r.lateral_error, q.lateral, 0.05);
}

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
const float kInff = std::numeric_limits<float>::infinity();

using syn::board;
using syn::laneCircle;
using syn::laserAlong;
using syn::ObjectScene;
using syn::objectScene;

// Beam angle in the laser frame (castScan's beams start at -90 deg).
double beamAngle(const ScanView& v, std::size_t i) { return v.angle_min + static_cast<double>(i) * v.angle_increment; }
}  // namespace

// An object in the lane whose every beam is unreadable (a retro-reflective
// vest dazzling the scanner, a black coat: NaN) makes the corridor unknown:
// NaN obstacle distance with the rows still found, and the unknown stretch
// starting at the scanner, which sits inside the corridor.
TEST_P(BothMethods, UnreadableObjectInTheLaneIsUnknown)
{
  std::mt19937 rng(61);
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (double ahead : { 3.0, 6.0, 10.0 })
    {
      RowDetector det(configFor(GetParam()));
      syn::LaneParams lp;
      lp.lateral = 0.1;
      lp.heading = 2.0 * kDeg;
      ObjectScene o;
      const double along = syn::ScanParams().laser.x + ahead;
      objectScene(lp, { laneCircle(lp, along, 0.0, 0.25) }, res, &rng, &o);
      ASSERT_GE(o.on.size(), 2u) << "res " << res << " ahead " << ahead;
      // Readable, the object is an obstacle at its near face.
      const RowEstimateResult& seen = det.detect(o.scan.view, o.sp.laser);
      ASSERT_TRUE(seen.valid) << seen.failure;
      EXPECT_NEAR(seen.obstacle_distance, along - 0.25, kObstacleTol) << "res " << res << " ahead " << ahead;
      EXPECT_TRUE(std::isinf(seen.unknown_distance));
      for (std::size_t i : o.on)
        o.scan.ranges[i] = kNaNf;
      const RowEstimateResult& r = det.detect(o.scan.view, o.sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      EXPECT_TRUE(std::isnan(r.obstacle_distance))
          << "res " << res << " ahead " << ahead << ": " << r.obstacle_distance;
      EXPECT_EQ(r.unknown_beams, static_cast<int>(o.on.size())) << "res " << res << " ahead " << ahead;
      EXPECT_NEAR(r.unknown_distance, laserAlong(lp, o.sp), 0.05) << "res " << res << " ahead " << ahead;
    }
  }
}

// With the scanner outside the corridor (vehicle 1 m right of the centreline,
// a 0.52 m half-corridor), the unknown stretch begins where the unreadable
// rays enter the corridor; unreadable beams whose rays run away from it
// (towards the near row and behind it) are ignored.
TEST_P(BothMethods, UnknownBeginsWhereTheRaysEnterTheCorridor)
{
  std::mt19937 rng(67);
  RowDetectorConfig c = configFor(GetParam());
  c.corridor_margin = 0.9;
  RowDetector det(c);
  syn::LaneParams lp;
  lp.lateral = 1.0;
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  const std::vector<float> clean = s.ranges;
  const RowEstimateResult& base = det.detect(s.view, sp.laser);
  ASSERT_TRUE(base.valid) << base.failure;
  ASSERT_TRUE(std::isinf(base.obstacle_distance));
  const double half = 0.5 * (lp.row_width - 2.0 * lp.trunk_radius) - c.corridor_margin;
  const double outside = lp.lateral - sp.laser.y - half;  // m from the laser to the corridor's edge
  ASSERT_GT(outside, 0.3);

  // Forward-right beams, 20-40 deg right of the vehicle: away from the corridor.
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
  {
    const double a = beamAngle(s.view, i) + sp.laser.yaw;
    if (a <= -20.0 * kDeg && a >= -40.0 * kDeg)
      s.ranges[i] = kNaNf;
  }
  const RowEstimateResult& away = det.detect(s.view, sp.laser);
  ASSERT_TRUE(away.valid) << away.failure;
  EXPECT_TRUE(std::isinf(away.obstacle_distance)) << away.obstacle_distance;
  EXPECT_EQ(away.unknown_beams, 0);
  EXPECT_TRUE(std::isinf(away.unknown_distance));

  // Forward-left beams, 20-24 deg: into the corridor, entering it
  // outside / tan(a) ahead of the laser; the nearest entry is the steepest beam's.
  s.ranges = clean;
  s.view.ranges = s.ranges.data();
  double expected = RowEstimateResult::kInf;
  int nan_beams = 0;
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
  {
    const double a = beamAngle(s.view, i) + sp.laser.yaw;
    if (a >= 20.0 * kDeg && a <= 24.0 * kDeg)
    {
      s.ranges[i] = kNaNf;
      ++nan_beams;
      expected = std::min(expected, sp.laser.x + outside / std::tan(a));
    }
  }
  const RowEstimateResult& into = det.detect(s.view, sp.laser);
  ASSERT_TRUE(into.valid) << into.failure;
  EXPECT_TRUE(std::isnan(into.obstacle_distance)) << into.obstacle_distance;
  EXPECT_EQ(into.unknown_beams, nan_beams);
  EXPECT_NEAR(into.unknown_distance, expected, 0.15);
  EXPECT_GT(into.unknown_distance, sp.laser.x + 0.5);
}

// A single unreadable beam is a dropout, however many of them there are, and
// how many in a row count is obstacle_min_points.
TEST_P(BothMethods, SingleUnreadableBeamIsADropout)
{
  std::mt19937 rng(71);
  syn::LaneParams lp;
  lp.lateral = -0.1;
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  Scan s;
  syn::castScan(syn::makeLane(lp, &rng), sp, &rng, &s.ranges, &s.view);
  const std::vector<float> clean = s.ranges;
  const std::size_t ahead = s.ranges.size() / 2;  // the beam straight ahead
  for (int min_points : { 2, 3 })
  {
    RowDetectorConfig c = configFor(GetParam());
    c.obstacle_min_points = min_points;
    RowDetector det(c);
    // The beam straight ahead, then every third beam of the scan.
    for (int pattern = 0; pattern < 2; ++pattern)
    {
      s.ranges = clean;
      s.view.ranges = s.ranges.data();
      for (std::size_t i = 0; i < s.ranges.size(); ++i)
        if (pattern == 0 ? i == ahead : i % 3 == 0)
          s.ranges[i] = kNaNf;
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      EXPECT_TRUE(std::isinf(r.obstacle_distance) && r.obstacle_distance > 0.0)
          << "min_points " << min_points << " pattern " << pattern << ": " << r.obstacle_distance;
      EXPECT_EQ(r.unknown_beams, 0);
      EXPECT_TRUE(std::isinf(r.unknown_distance));
    }
    // obstacle_min_points - 1 unreadable beams in a row straight ahead are
    // still dropouts, obstacle_min_points are not.
    for (int run = min_points - 1; run <= min_points; ++run)
    {
      s.ranges = clean;
      s.view.ranges = s.ranges.data();
      for (int k = 0; k < run; ++k)
        s.ranges[ahead + static_cast<std::size_t>(k)] = kNaNf;
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << r.failure;
      if (run < min_points)
      {
        EXPECT_TRUE(std::isinf(r.obstacle_distance)) << "min_points " << min_points << " run " << run;
        EXPECT_EQ(r.unknown_beams, 0);
      }
      else
      {
        EXPECT_TRUE(std::isnan(r.obstacle_distance)) << "min_points " << min_points << " run " << run;
        EXPECT_EQ(r.unknown_beams, run);
      }
    }
  }
}

// Sideways unreadable beams only cross the corridor beside the scanner: a
// reflector on a trunk 80 deg to the side must not stop the tractor, nor may
// every beam beyond 70 deg to either side. The same reflector on a trunk 2 m
// ahead (37 deg) hides the lane ahead; with unknown_min_depth 0 so do the
// sideways beams.
TEST_P(BothMethods, SidewaysUnreadableBeamsBesideTheScannerAreIgnored)
{
  std::mt19937 rng(73);
  syn::LaneParams lp;
  syn::ScanParams sp;
  sp.resolution = 0.5 * kDeg;
  sp.noise = 0.025;
  const std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
  Scan s;
  std::vector<int> hit;
  syn::castScan(circles, sp, &rng, &s.ranges, &s.view, &hit);
  const std::vector<float> clean = s.ranges;
  // The beams that hit the left-row trunk whose centre is `ahead` m in front of the laser.
  auto trunkBeams = [&](double ahead)
  {
    std::vector<std::size_t> beams;
    for (std::size_t i = 0; i < hit.size(); ++i)
    {
      if (hit[i] < 0)
        continue;
      const syn::Circle& t = circles[static_cast<std::size_t>(hit[i])];
      if (t.y > 0.0 && std::fabs(t.x - (sp.laser.x + ahead)) < 0.3)
        beams.push_back(i);
    }
    return beams;
  };
  RowDetector det(configFor(GetParam()));
  const std::vector<std::size_t> side = trunkBeams(0.2);   // 82 deg to the left
  const std::vector<std::size_t> front = trunkBeams(2.2);  // 34 deg to the left
  ASSERT_GE(side.size(), 4u);
  ASSERT_GE(front.size(), 2u);

  s.ranges = clean;
  for (std::size_t i : side)
    s.ranges[i] = kNaNf;
  const RowEstimateResult& r80 = det.detect(s.view, sp.laser);
  ASSERT_TRUE(r80.valid) << r80.failure;
  EXPECT_TRUE(std::isinf(r80.obstacle_distance)) << r80.obstacle_distance;
  EXPECT_EQ(r80.unknown_beams, 0);

  s.ranges = clean;
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
    if (std::fabs(beamAngle(s.view, i) + sp.laser.yaw) >= 70.0 * kDeg)
      s.ranges[i] = kNaNf;
  const RowEstimateResult& wide = det.detect(s.view, sp.laser);
  ASSERT_TRUE(wide.valid) << wide.failure;
  EXPECT_TRUE(std::isinf(wide.obstacle_distance)) << wide.obstacle_distance;
  EXPECT_EQ(wide.unknown_beams, 0);
  EXPECT_TRUE(std::isinf(wide.unknown_distance));

  s.ranges = clean;
  for (std::size_t i : front)
    s.ranges[i] = kNaNf;
  const RowEstimateResult& r34 = det.detect(s.view, sp.laser);
  ASSERT_TRUE(r34.valid) << r34.failure;
  EXPECT_TRUE(std::isnan(r34.obstacle_distance)) << r34.obstacle_distance;
  EXPECT_EQ(r34.unknown_beams, static_cast<int>(front.size()));

  RowDetectorConfig c = configFor(GetParam());
  c.unknown_min_depth = 0.0;
  RowDetector any(c);
  s.ranges = clean;
  for (std::size_t i : side)
    s.ranges[i] = kNaNf;
  const RowEstimateResult& r0 = any.detect(s.view, sp.laser);
  ASSERT_TRUE(r0.valid) << r0.failure;
  EXPECT_TRUE(std::isnan(r0.obstacle_distance)) << r0.obstacle_distance;
}

// -Inf (REP 117: too close to measure) and values below range_min are
// unreadable like NaN; +Inf and values beyond range_max are "nothing in
// range": the lane stays clear.
TEST_P(BothMethods, TooCloseIsUnreadableAndOutOfRangeIsClear)
{
  std::mt19937 rng(79);
  syn::LaneParams lp;
  lp.lateral = 0.2;
  lp.heading = -3.0 * kDeg;
  ObjectScene o;
  const double along = syn::ScanParams().laser.x + 4.0;
  objectScene(lp, { laneCircle(lp, along, 0.0, 0.25) }, 0.5, &rng, &o);
  ASSERT_GE(o.on.size(), 4u);
  const std::vector<float> clean = o.scan.ranges;
  ASSERT_GT(o.scan.view.range_min, 0.02);
  struct Case
  {
    const char* name;
    float value;
    bool unknown;
  };
  const Case cases[] = { { "-Inf", -kInff, true },
                         { "0.02 (below range_min)", 0.02f, true },
                         { "0 (below range_min)", 0.0f, true },
                         { "NaN", kNaNf, true },
                         { "+Inf", kInff, false },
                         { "100 (beyond range_max)", 100.0f, false } };
  RowDetector det(configFor(GetParam()));
  for (const Case& k : cases)
  {
    o.scan.ranges = clean;
    for (std::size_t i : o.on)
      o.scan.ranges[i] = k.value;
    const RowEstimateResult& r = det.detect(o.scan.view, o.sp.laser);
    ASSERT_TRUE(r.valid) << k.name << ": " << r.failure;
    if (k.unknown)
    {
      EXPECT_TRUE(std::isnan(r.obstacle_distance)) << k.name << ": " << r.obstacle_distance;
      EXPECT_EQ(r.unknown_beams, static_cast<int>(o.on.size())) << k.name;
      EXPECT_NEAR(r.unknown_distance, laserAlong(lp, o.sp), 0.05) << k.name;
    }
    else
    {
      EXPECT_TRUE(std::isinf(r.obstacle_distance) && r.obstacle_distance > 0.0)
          << k.name << ": " << r.obstacle_distance;
      EXPECT_EQ(r.unknown_beams, 0) << k.name;
      EXPECT_TRUE(std::isinf(r.unknown_distance)) << k.name;
    }
  }
}

// An object whose middle beams are unreadable (a dark coat between two
// readable sleeves, a board with a reflective middle) and whose edges return
// is one obstacle at its distance: the unreadable beams bridge the cluster and
// are explained by it. On its own each edge (one or two returns) is narrower
// than obstacle_min_width. A round object's edges may lie further apart in
// range than obstacle_cluster_radius; then its middle is unknown, never clear.
TEST_P(BothMethods, ObjectWithUnreadableMiddleIsOneObstacle)
{
  std::mt19937 rng(83);
  const double min_width = configFor(GetParam()).obstacle_min_width;
  for (double res : { 1.0, 0.5 })
  {
    for (double ahead : { 3.0, 5.0 })
    {
      for (std::size_t keep : { 1u, 2u })
      {
        for (int round = 0; round < 2; ++round)
        {
          RowDetector det(configFor(GetParam()));
          syn::LaneParams lp;
          lp.lateral = -0.15;
          lp.heading = 2.5 * kDeg;
          const double along = syn::ScanParams().laser.x + ahead;
          ObjectScene o;
          objectScene(lp,
                      round ? std::vector<syn::Circle>{ laneCircle(lp, along + 0.3, 0.0, 0.3) } : board(lp, along, 0.5),
                      res, &rng, &o);
          const std::string what = std::string(round ? "round" : "board") + " res " + std::to_string(res) + " ahead " +
                                   std::to_string(ahead) + " keep " + std::to_string(keep);
          ASSERT_GE(o.on.size(), 2 * keep + 2) << what;
          // The edges alone are no obstacle: their chord is under obstacle_min_width.
          ASSERT_LT(2.0 * (ahead + 0.3) * std::sin(0.5 * res * kDeg * (static_cast<double>(keep) - 1.0)), min_width);
          for (std::size_t k = keep; k + keep < o.on.size(); ++k)
            o.scan.ranges[o.on[k]] = kNaNf;
          const RowEstimateResult& r = det.detect(o.scan.view, o.sp.laser);
          ASSERT_TRUE(r.valid) << what << ": " << r.failure;
          if (round)
          {
            EXPECT_FALSE(std::isinf(r.obstacle_distance)) << what;
            if (std::isfinite(r.obstacle_distance))
              EXPECT_NEAR(r.obstacle_distance, along + 0.15, 0.15 + kObstacleTol) << what;
            continue;
          }
          EXPECT_NEAR(r.obstacle_distance, along, kObstacleTol) << what;
          EXPECT_EQ(r.unknown_beams, 0) << what;
          EXPECT_TRUE(std::isinf(r.unknown_distance)) << what;
        }
      }
    }
  }
}

// The weed scenes of WeedsAreNotObstacles and the realistic scenes' clutter,
// with isolated dropouts (one beam in 20, never two in a row) and every beam
// that hits something more than 75 deg to the side unreadable, give no false
// unknowns: the lane stays clear in every scene that is clear without them.
TEST_P(BothMethods, DropoutsAndSidewaysReflectorsGiveNoFalseUnknowns)
{
  std::mt19937 rng(89);
  std::uniform_real_distribution<double> rad_d(0.02, 0.04);
  std::uniform_real_distribution<double> ahead_d(0.5, 10.0);
  std::uniform_real_distribution<double> across_d(-0.9, 0.9);
  std::uniform_int_distribution<int> drop_d(0, 19);
  int scenes = 0;
  int dropped = 0;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    for (int k = 0; k < 20; ++k)
    {
      RowDetector det(configFor(GetParam()));
      syn::LaneParams lp;
      lp.lateral = k < 10 ? 0.1 : 0.3 * std::sin(0.7 * k);
      lp.heading = k < 10 ? 2.0 * kDeg : 5.0 * kDeg * std::cos(0.5 * k);
      if (k >= 10)
      {
        lp.jitter = 0.03;
        lp.missing_prob = 0.15;
        lp.clutter = 12;
        lp.clutter_radius = rad_d(rng);
      }
      syn::ScanParams sp;
      sp.resolution = res * kDeg;
      sp.noise = 0.025;
      std::vector<syn::Circle> circles = syn::makeLane(lp, &rng);
      double dx, dy, nx, ny;
      syn::laneAxes(lp.heading, &dx, &dy, &nx, &ny);
      for (int i = 0; k < 10 && i < 1 + k % 4; ++i)
      {
        const double t = sp.laser.x + (k < 5 && i == 0 ? 0.5 + 0.2 * k : ahead_d(rng));
        const double o = lp.lateral + across_d(rng);
        circles.push_back({ t * dx + o * nx, t * dy + o * ny, rad_d(rng) });
      }
      Scan s;
      std::vector<int> hit;
      syn::castScan(circles, sp, &rng, &s.ranges, &s.view, &hit);
      const RowEstimateResult& clean = det.detect(s.view, sp.laser);
      if (!clean.valid || !std::isinf(clean.obstacle_distance))
        continue;
      ++scenes;
      bool last = false;
      for (std::size_t i = 0; i < s.ranges.size(); ++i)
      {
        const bool sideways = std::fabs(beamAngle(s.view, i) + sp.laser.yaw - lp.heading) > 75.0 * kDeg;
        // A sideways run, then isolated dropouts (never next to another unreadable beam).
        const bool drop = (sideways && hit[i] >= 0) || (!last && drop_d(rng) == 0);
        if (drop)
        {
          s.ranges[i] = kNaNf;
          ++dropped;
        }
        last = drop;
      }
      const RowEstimateResult& r = det.detect(s.view, sp.laser);
      ASSERT_TRUE(r.valid) << "res " << res << " scene " << k << ": " << r.failure;
      EXPECT_TRUE(std::isinf(r.obstacle_distance) && r.obstacle_distance > 0.0)
          << "res " << res << " scene " << k << ": " << r.obstacle_distance << ", " << r.unknown_beams
          << " unknown beams from " << r.unknown_distance << " m";
      EXPECT_EQ(r.unknown_beams, 0) << "res " << res << " scene " << k;
    }
  }
  std::printf("  %d clear scenes, %d unreadable beams, no unknown\n", scenes, dropped);
  EXPECT_GE(scenes, 55);
}

// Once its buffers have grown, detect() allocates nothing beyond what its
// line finder does (the rasteriser's grid clear, the Hough peaks' sort and
// cv::HoughLines), on clear scans and on scans whose unreadable beams make the
// corridor unknown, bridge an obstacle cluster or are dropouts.
TEST_P(BothMethods, DetectAllocatesNothingBeyondTheLineFinder)
{
  std::mt19937 rng(97);
  syn::LaneParams lp;
  lp.lateral = 0.1;
  lp.clutter = 6;
  const double along = syn::ScanParams().laser.x + 4.0;
  std::vector<ObjectScene> scenes(4);
  objectScene(lp, board(lp, along, 0.5), 0.5, &rng, &scenes[0]);  // an obstacle
  objectScene(lp, board(lp, along, 0.5), 0.5, &rng, &scenes[1]);
  for (std::size_t k = 2; k + 2 < scenes[1].on.size(); ++k)
    scenes[1].scan.ranges[scenes[1].on[k]] = kNaNf;  // bridged
  objectScene(lp, { laneCircle(lp, along, 0.0, 0.25) }, 0.5, &rng, &scenes[2]);
  for (std::size_t i : scenes[2].on)
    scenes[2].scan.ranges[i] = kNaNf;  // unknown
  objectScene(lp, {}, 0.25, &rng, &scenes[3]);
  for (std::size_t i = 0; i < scenes[3].scan.ranges.size(); i += 7)
    scenes[3].scan.ranges[i] = kNaNf;  // dropouts
  RowDetector det(configFor(GetParam()));
  LineFinder finder(configFor(GetParam()).finder);
  for (int warm = 0; warm < 3; ++warm)
    for (const ObjectScene& o : scenes)
    {
      det.detect(o.scan.view, o.sp.laser, 0.01 * warm);
      finder.findLines(o.scan.view, o.sp.laser);
    }
  const bool expect_unknown[4] = { false, false, true, false };
  for (std::size_t k = 0; k < scenes.size(); ++k)
  {
    const ObjectScene& o = scenes[k];
    const std::uint64_t a0 = orchard_perception::test::allocationCount();
    finder.findLines(o.scan.view, o.sp.laser);
    const std::uint64_t a1 = orchard_perception::test::allocationCount();
    const RowEstimateResult& r = det.detect(o.scan.view, o.sp.laser, 0.05 + 0.01 * k);
    const std::uint64_t a2 = orchard_perception::test::allocationCount();
    ASSERT_TRUE(r.valid) << "scene " << k << ": " << r.failure;
    EXPECT_EQ(std::isnan(r.obstacle_distance), expect_unknown[k]) << "scene " << k;
    EXPECT_EQ(a2 - a1, a1 - a0) << "scene " << k << ": detect() " << a2 - a1 << " allocations, its line finder "
                                << a1 - a0;
  }
}

// Once its buffers have grown, the line finder allocates nothing of its own:
// with the polar Hough nothing at all, with the grid Hough exactly what
// cv::HoughLines allocates on that grid (its accumulator and peak list),
// and so does detect() (see DetectAllocatesNothingBeyondTheLineFinder).
TEST(LineFinder, AllocatesOnlyInsideCvHoughLines)
{
  std::mt19937 rng(61);
  std::vector<Scan> scans;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    syn::LaneParams lp;
    lp.lateral = 0.2;
    lp.clutter = 12;
    lp.canopy_prob = 0.3;
    syn::ScanParams sp;
    sp.resolution = res * kDeg;
    sp.noise = 0.025;
    scans.push_back(syn::castLane(lp, sp, &rng));
  }
  const Pose2D laser = syn::ScanParams().laser;
  for (HoughMethod m : { HoughMethod::Grid, HoughMethod::Polar })
  {
    RowDetectorConfig c = configFor(m);
    LineFinder finder(c.finder);
    RowDetector det(c);
    for (int warm = 0; warm < 3; ++warm)
      for (const Scan& s : scans)
      {
        finder.findLines(s.view, laser);
        det.detect(s.view, laser, 0.01 * warm);
      }
    std::vector<cv::Vec3f> peaks;
    peaks.reserve(1024);
    cv::Mat grid;
    for (std::size_t k = 0; k < scans.size(); ++k)
    {
      const std::uint64_t a0 = orchard_perception::test::allocationCount();
      const std::size_t n = finder.findLines(scans[k].view, laser).size();
      const std::uint64_t a1 = orchard_perception::test::allocationCount();
      det.detect(scans[k].view, laser, 0.05 + 0.01 * k);
      const std::uint64_t a2 = orchard_perception::test::allocationCount();
      ASSERT_GE(n, 2u);
      std::uint64_t hough = 0;
      if (m == HoughMethod::Grid)
      {
        // The same call as the finder's: one pixel per rho step, the heading
        // range around the travel direction (image angle pi/2).
        finder.rasterizer().grid().copyTo(grid);
        const double h = c.finder.direction_range;
        const std::uint64_t h0 = orchard_perception::test::allocationCount();
        cv::HoughLines(grid, peaks, 1.0, c.finder.theta_resolution, c.finder.threshold, 0, 0, M_PI_2 - h, M_PI_2 + h);
        hough = orchard_perception::test::allocationCount() - h0;
        EXPECT_GT(hough, 0u);
      }
      EXPECT_EQ(a1 - a0, hough) << houghMethodName(m) << " scan " << k;
      EXPECT_EQ(a2 - a1, hough) << houghMethodName(m) << " scan " << k << ": detect()";
    }
  }
}

TEST(RowDetector, RejectsBadConfig)
{
  RowDetectorConfig c;
  c.max_row_width = c.min_row_width;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.expected_row_width = 20.0;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.finder.threshold = 1;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.obstacle_min_width = -0.1;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.consistency_offset = 0.0;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.consistency_reject_limit = -1;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c = RowDetectorConfig();
  c.unknown_min_depth = -0.1;
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
  c.unknown_min_depth = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RowDetector d(c), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Methods, BothMethods, ::testing::Values(HoughMethod::Grid, HoughMethod::Polar), methodName);

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(RowDetector, WithoutALaneAnObstacleOnTheOwnWayIsStillReported)
{
  // No rows in view (a long gap), a post 4 m ahead of the laser in the
  // vehicle's way: the estimate is invalid, the post is reported; one 1.5 m
  // to the side (outside the body) is not; none without a vehicle.
  std::mt19937 rng(29);
  syn::LaneParams lp;
  lp.left_row = false;
  lp.right_row = false;
  RowDetectorConfig c;
  c.vehicle_front = syn::ScanParams().laser.x + 0.3;
  c.vehicle_half_width = 0.8;
  c.vehicle_turn_radius = 3.0;
  const double laser = syn::laserAlong(lp, syn::ScanParams());
  syn::ObjectScene o;
  syn::objectScene(lp, { syn::laneCircle(lp, laser + 4.0, 0.1, 0.15) }, 0.5, &rng, &o);
  RowDetector det(c);
  const RowEstimateResult& r = det.detect(o.scan.view, o.sp.laser);
  ASSERT_FALSE(r.valid);
  EXPECT_NEAR(r.obstacle_distance, laser + 4.0 - 0.15, 0.08);
  EXPECT_TRUE(std::isnan(r.unknown_distance));
  RowDetector no_vehicle;
  EXPECT_TRUE(std::isnan(no_vehicle.detect(o.scan.view, o.sp.laser).obstacle_distance));
  syn::objectScene(lp, { syn::laneCircle(lp, laser + 4.0, 1.5, 0.15) }, 0.5, &rng, &o);
  EXPECT_TRUE(std::isnan(det.detect(o.scan.view, o.sp.laser).obstacle_distance));
  // Unreadable beams straight ahead: where they hide the own way from.
  syn::objectScene(lp, {}, 0.5, &rng, &o);
  const std::size_t mid = o.scan.ranges.size() / 2;
  for (std::size_t k = mid - 3; k <= mid + 3; ++k)
    o.scan.ranges[k] = std::numeric_limits<float>::quiet_NaN();
  const RowEstimateResult& h = det.detect(o.scan.view, o.sp.laser);
  ASSERT_FALSE(h.valid);
  EXPECT_TRUE(std::isnan(h.obstacle_distance));
  EXPECT_TRUE(std::isfinite(h.unknown_distance));
}
