/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// The detector on scans recorded from the simulated stack in generated
// orchards (make_world --family families/default.yaml) and the block world,
// where earlier versions reported obstacles that were not there:
//   wide_canopy_seed5   4.44 m lane, crowns 0.82 m in radius: the two row
//                       lines fitted 4 deg apart, and a corridor of the width
//                       at their foot took in the crowns 5 m ahead.
//   hedgerow_seed7      touching crowns 0.81 m in radius, rows lost: the
//                       tractor's own way, with a margin, took in the crowns.
//   narrow_lane_seed3   2.51 m lane: the same with 0.25 m crowns.
//   block_lane_end      worlds/block.yaml near a row's end: a centreline fitted
//                       0.3 m off put a trunk beside the scanner in the corridor.
//   one_row_crowns_seed7  a 3.62 m lane of crowns 0.81 m in radius, 1.5 m
//                       apart (scans cast by orchard_sim along the path of a
//                       run that stopped there): in the scans where only the
//                       right row was found, the left crowns bulged into a
//                       corridor kept corridor_margin inside the inferred row.
// Each label runs through one detector in stamp order, as the node runs it,
// with the tractor of orchard_bringup's tractor.yaml as its vehicle.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "orchard_perception/row_detector.h"

using namespace orchard_perception;  // NOLINT

namespace
{
struct RecordedScan
{
  double stamp = 0.0;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  Pose2D laser;
  std::vector<float> ranges;
};

// label -> scans, in file order (one scan per line: label stamp angle_min
// angle_increment range_min range_max laser_x laser_y laser_yaw count ranges...)
std::map<std::string, std::vector<RecordedScan>> load()
{
  std::map<std::string, std::vector<RecordedScan>> out;
  std::ifstream f(FAMILY_SCANS);
  std::string line;
  while (std::getline(f, line))
  {
    std::istringstream in(line);
    std::string label;
    RecordedScan s;
    int n = 0;
    in >> label >> s.stamp >> s.angle_min >> s.angle_increment >> s.range_min >> s.range_max >> s.laser.x >>
        s.laser.y >> s.laser.yaw >> n;
    for (int i = 0; i < n; ++i)
    {
      std::string v;
      in >> v;
      s.ranges.push_back(std::stof(v));
    }
    if (in && static_cast<int>(s.ranges.size()) == n)
      out[label].push_back(s);
  }
  return out;
}

// The row detector's defaults and tractor.yaml's footprint and steering:
// front 3.2 m, half width 0.8 m, wheelbase 2.1 m at 35 deg.
RowDetectorConfig tractorConfig()
{
  RowDetectorConfig c;
  c.vehicle_front = 3.2;
  c.vehicle_half_width = 0.8;
  c.vehicle_turn_radius = 2.1 / std::tan(35.0 * M_PI / 180.0);
  return c;
}

struct Tally
{
  int scans = 0;
  int valid = 0;
  int obstacles = 0;  // finite obstacle_distance, valid or not
  int near = 0;       // ... nearer than 8 m: where a stop from 1.43 m/s begins (2 m at 0.5 m/s^2,
                      // the 3.2 m front and the 1 m stop margin: 6.2 m), with its window
};

Tally run(const std::vector<RecordedScan>& scans, const RowDetectorConfig& config = tractorConfig())
{
  RowDetector det(config);
  Tally t;
  for (const RecordedScan& s : scans)
  {
    ScanView v;
    v.ranges = s.ranges.data();
    v.count = s.ranges.size();
    v.angle_min = s.angle_min;
    v.angle_increment = s.angle_increment;
    v.range_min = s.range_min;
    v.range_max = s.range_max;
    const RowEstimateResult& r = det.detect(v, s.laser, s.stamp);
    ++t.scans;
    t.valid += r.valid ? 1 : 0;
    t.obstacles += std::isfinite(r.obstacle_distance) ? 1 : 0;
    t.near += r.obstacle_distance < 8.0 ? 1 : 0;
  }
  return t;
}

const std::map<std::string, std::vector<RecordedScan>>& scans()
{
  static const std::map<std::string, std::vector<RecordedScan>> all = load();
  return all;
}
}  // namespace

TEST(FamilyScans, AllLabelsLoaded)
{
  for (const char* label :
       { "wide_canopy_seed5", "hedgerow_seed7", "narrow_lane_seed3", "block_lane_end", "one_row_crowns_seed7" })
    EXPECT_GE(scans().count(label) ? scans().at(label).size() : 0u, 9u) << label;
}

TEST(FamilyScans, CrownsBulgingOverConvergingRowLinesAreNotObstacles)
{
  const Tally t = run(scans().at("wide_canopy_seed5"));
  EXPECT_GE(t.valid, t.scans * 8 / 10);
  EXPECT_EQ(t.obstacles, 0);
}

TEST(FamilyScans, CrownsBesideTheTractorsOwnWayAreNotObstacles)
{
  for (const char* label : { "hedgerow_seed7", "narrow_lane_seed3" })
  {
    const Tally t = run(scans().at(label));
    EXPECT_EQ(t.obstacles, 0) << label << ": " << t.valid << " of " << t.scans << " valid";
  }
  // A vehicle 0.3 m wider each side (its own way with corridor_margin) takes the crowns in.
  RowDetectorConfig wider = tractorConfig();
  wider.vehicle_half_width += wider.corridor_margin;
  EXPECT_GT(run(scans().at("narrow_lane_seed3"), wider).obstacles + run(scans().at("hedgerow_seed7"), wider).obstacles,
            0);
}

TEST(FamilyScans, TrunksBesideTheScannerNearARowsEndAreNotObstacles)
{
  const Tally t = run(scans().at("block_lane_end"));
  EXPECT_GE(t.valid, t.scans / 2);  // the last trees: many scans see too few of them
  EXPECT_EQ(t.obstacles, 0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(FamilyScans, WithOneRowSeenTheOtherRowsCrownsAreNotObstacles)
{
  const std::vector<RecordedScan>& seq = scans().at("one_row_crowns_seed7");
  // orchard_bringup's detector.yaml keeps 8 Hough lines
  RowDetectorConfig c = tractorConfig();
  c.finder.max_lines = 8;
  const Tally t = run(seq, c);
  EXPECT_GE(t.valid, t.scans * 9 / 10);
  EXPECT_EQ(t.near, 0) << t.obstacles << " obstacles at any distance";
  // Kept only corridor_margin inside the inferred row, as without the row
  // lines' residuals, the crowns are in the corridor.
  c.corridor_margin_rms = 0.0;
  EXPECT_GT(run(seq, c).near, 0);
}
