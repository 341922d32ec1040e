/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Golden test: RowDetector's whole output (every field of RowEstimateResult,
// the learned width and the Hough candidates) on a fixed sequence of
// synthetic scans, compared field by field with test/data/row_detector_golden.txt.
// The sequence walks through every path of detect(): pairs, lone rows, width
// learning and relearning, the consistency gate (held outliers, accepted
// changes, stale references), end of row, obstacles, unreadable corridors and
// bad input. Doubles are compared exactly (written as hex floats).
// ROW_DETECTOR_GOLDEN_WRITE=1 rewrites the file from the current code.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "orchard_perception/row_detector.h"
#include "synthetic_orchard.h"

using namespace orchard_perception;  // NOLINT
namespace syn = orchard_perception::synthetic;

namespace
{
const double kDeg = M_PI / 180.0;
const float kNaNf = std::numeric_limits<float>::quiet_NaN();

struct Scene
{
  std::string label;
  syn::Scan scan;
  Pose2D laser;
  double dt = 1.0 / 75.0;  // s since the previous scene
};

syn::LaneParams lane(double lateral, double heading, double width = 3.0)
{
  syn::LaneParams lp;
  lp.lateral = lateral;
  lp.heading = heading;
  lp.row_width = width;
  return lp;
}

syn::ScanParams scanAt(double res_deg, double noise = 0.025)
{
  syn::ScanParams sp;
  sp.resolution = res_deg * kDeg;
  sp.noise = noise;
  return sp;
}

void add(std::vector<Scene>* out, const std::string& label, syn::Scan s, const Pose2D& laser, double dt = 1.0 / 75.0)
{
  Scene sc;
  sc.label = label;
  sc.scan = std::move(s);
  sc.laser = laser;
  sc.dt = dt;
  out->push_back(std::move(sc));
}

void addLane(std::vector<Scene>* out, const std::string& label, const syn::LaneParams& lp, const syn::ScanParams& sp,
             std::mt19937* rng)
{
  add(out, label, syn::castLane(lp, sp, rng), sp.laser);
}

// Every scene of the sequence, built once from a fixed seed.
std::vector<Scene> makeScenes()
{
  std::mt19937 rng(2026);
  std::vector<Scene> out;
  // A lone row before any pair (no width known without a prior).
  {
    syn::LaneParams lp = lane(0.1, 2.0 * kDeg);
    lp.right_row = false;
    addLane(&out, "first_lone_row", lp, scanAt(0.5), &rng);
  }
  // Clean pairs at each resolution, then a steady realistic lane.
  for (double res : { 1.0, 0.5, 0.25 })
    addLane(&out, "clean", lane(0.1, 2.0 * kDeg), scanAt(res, 0.0), &rng);
  for (int k = 0; k < 12; ++k)
  {
    syn::LaneParams lp = lane(0.1 + 0.01 * k, (2.0 - 0.2 * k) * kDeg);
    lp.jitter = 0.03;
    lp.missing_prob = 0.15;
    lp.clutter = 12;
    lp.canopy_prob = k < 6 ? 0.25 : 1.0;
    addLane(&out, "realistic", lp, scanAt(k % 3 == 0 ? 1.0 : 0.5), &rng);
  }
  // Lone rows: the centreline from the learned width.
  for (int k = 0; k < 4; ++k)
  {
    syn::LaneParams lp = lane(0.15, 1.0 * kDeg);
    lp.left_row = k % 2 == 0;
    lp.right_row = !lp.left_row;
    addLane(&out, "lone_row", lp, scanAt(0.5), &rng);
  }
  // A weak lone row (few trees), then a canopy-edge line beside the left row
  // with the right row hidden (an outlier for the gate).
  {
    syn::LaneParams lp = lane(0.15, 1.0 * kDeg);
    lp.right_row = false;
    lp.along_start = 2.5;
    lp.along_end = 6.5;
    addLane(&out, "weak_row", lp, scanAt(0.5), &rng);
  }
  for (int k = 0; k < 2; ++k)
  {
    syn::LaneParams lp = lane(0.15, 1.0 * kDeg);
    lp.right_row = false;
    std::vector<syn::Circle> c = syn::makeLane(lp, &rng);
    const double a = lp.heading - 5.0 * kDeg;
    const double o = lp.lateral + 0.5 * lp.row_width - 0.45;
    for (double t = 3.0; t <= 8.0; t += 0.12)
      c.push_back({ t * std::cos(a) - o * std::sin(a), t * std::sin(a) + o * std::cos(a), 0.04 });
    const syn::ScanParams sp = scanAt(1.0);
    syn::Scan s;
    syn::castScan(c, sp, &rng, &s.ranges, &s.view);
    add(&out, "spurious", std::move(s), sp.laser);
  }
  for (int k = 0; k < 3; ++k)
    addLane(&out, "steady", lane(0.15, 1.0 * kDeg), scanAt(0.5), &rng);
  // A step change of the lane, held then accepted.
  for (int k = 0; k < 5; ++k)
    addLane(&out, "step", lane(0.6, 7.0 * kDeg), scanAt(0.5), &rng);
  // A wider lane: pairs off the learned width until it is learned afresh.
  for (int k = 0; k < 24; ++k)
  {
    syn::LaneParams lp = lane(0.6, 7.0 * kDeg, 4.2);
    lp.jitter = 0.02;
    addLane(&out, "wider", lp, scanAt(k % 2 == 0 ? 0.5 : 1.0), &rng);
  }
  // Neighbouring lanes' denser outer rows in view.
  for (int k = 0; k < 3; ++k)
  {
    syn::LaneParams lp = lane(0.5, 6.0 * kDeg, 4.2);
    std::vector<syn::Circle> c = syn::makeLane(lp, &rng);
    for (double y : { lp.lateral + 1.5 * lp.row_width, lp.lateral - 1.5 * lp.row_width })
      for (double x = -4.0; x < 40.0; x += 0.5)
        c.push_back({ x, y, 0.1 });
    const syn::ScanParams sp = scanAt(0.5);
    syn::Scan s;
    syn::castScan(c, sp, &rng, &s.ranges, &s.view);
    add(&out, "neighbours", std::move(s), sp.laser);
  }
  // Back to a 3 m lane after a pause longer than the reference's age limit.
  add(&out, "after_pause", syn::castLane(lane(-0.3, -4.0 * kDeg), scanAt(0.5), &rng), syn::ScanParams().laser, 0.8);
  for (int k = 0; k < 3; ++k)
    addLane(&out, "lane3", lane(-0.3, -4.0 * kDeg), scanAt(0.5), &rng);
  // Row ends, rows past the view.
  for (double end : { 4.0, 6.0, 8.0 })
  {
    syn::LaneParams lp = lane(-0.3, -4.0 * kDeg);
    lp.along_end = end;
    addLane(&out, "row_end", lp, scanAt(0.5), &rng);
  }
  // Obstacles: a board, a post, a round object; weeds close and far.
  const syn::LaneParams ol = lane(-0.3, -4.0 * kDeg);
  const double ahead = syn::ScanParams().laser.x;
  for (double res : { 1.0, 0.5, 0.25 })
  {
    syn::ObjectScene o;
    syn::objectScene(ol, syn::board(ol, ahead + 4.0, 0.5), res, &rng, &o);
    add(&out, "board", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, { syn::laneCircle(ol, ahead + 5.0, 0.0, 0.15) }, res, &rng, &o);
    add(&out, "post", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, { syn::laneCircle(ol, ahead + 0.8, 0.3, 0.03), syn::laneCircle(ol, ahead + 6.0, -0.4, 0.02) },
                     res, &rng, &o);
    add(&out, "weeds", std::move(o.scan), o.sp.laser);
  }
  // Unreadable beams: a vest (all NaN), a board with an unreadable middle,
  // dropouts, an object too close to range, sideways NaN beside the scanner.
  for (double res : { 1.0, 0.5, 0.25 })
  {
    syn::ObjectScene o;
    syn::objectScene(ol, { syn::laneCircle(ol, ahead + 5.0, 0.0, 0.25) }, res, &rng, &o);
    for (std::size_t i : o.on)
      o.scan.ranges[i] = kNaNf;
    add(&out, "vest", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, syn::board(ol, ahead + 4.0, 0.5), res, &rng, &o);
    for (std::size_t k = 2; k + 2 < o.on.size(); ++k)
      o.scan.ranges[o.on[k]] = kNaNf;
    add(&out, "bridged", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, {}, res, &rng, &o);
    for (std::size_t i = 0; i < o.scan.ranges.size(); i += 7)
      o.scan.ranges[i] = kNaNf;
    add(&out, "dropouts", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, { syn::laneCircle(ol, ahead + 3.0, 0.0, 0.25) }, res, &rng, &o);
    for (std::size_t i : o.on)
      o.scan.ranges[i] = 0.01f;
    add(&out, "too_close", std::move(o.scan), o.sp.laser);
    syn::objectScene(ol, {}, res, &rng, &o);
    for (std::size_t i = 0; i < 8; ++i)
      o.scan.ranges[i] = kNaNf;
    add(&out, "sideways", std::move(o.scan), o.sp.laser);
  }
  // Other mounts.
  for (const Pose2D& mount : { Pose2D{ 2.57, -0.056, 2.8 * kDeg }, Pose2D{ 0.5, 0.3, -5.0 * kDeg } })
  {
    syn::ScanParams sp = scanAt(0.5);
    sp.laser = mount;
    addLane(&out, "mount", lane(-0.3, -4.0 * kDeg), sp, &rng);
  }
  // Bad input.
  {
    syn::Scan s;
    s.view.angle_min = -M_PI_2;
    s.view.angle_increment = kDeg;
    add(&out, "empty", std::move(s), syn::ScanParams().laser);
    s = syn::Scan();
    s.ranges.assign(181, kNaNf);
    s.view.ranges = s.ranges.data();
    s.view.count = s.ranges.size();
    s.view.angle_min = -M_PI_2;
    s.view.angle_increment = kDeg;
    s.view.range_max = 80.0;
    add(&out, "all_nan", std::move(s), syn::ScanParams().laser);
    s = syn::castLane(ol, scanAt(1.0), &rng);
    s.view.angle_increment = 0.0;
    add(&out, "bad_angles", std::move(s), syn::ScanParams().laser);
    s = syn::castLane(ol, scanAt(1.0), &rng);
    add(&out, "bad_pose", std::move(s), Pose2D{ std::nan(""), 0.0, 0.0 });
    std::vector<float> few = { 1.5f, 2.0f, 1.5f };
    s = syn::Scan();
    s.ranges = few;
    s.view.ranges = s.ranges.data();
    s.view.count = s.ranges.size();
    s.view.angle_min = -M_PI_2;
    s.view.angle_increment = kDeg;
    add(&out, "few_returns", std::move(s), syn::ScanParams().laser);
  }
  addLane(&out, "final", ol, scanAt(0.5), &rng);
  return out;
}

// One double as its exact hex form; every NaN alike.
std::string hex(double v)
{
  if (std::isnan(v))
    return "nan";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%a", v);
  return buf;
}

std::string lineText(const Line& l)
{
  return hex(l.angle) + "," + hex(l.offset) + "," + std::to_string(l.votes) + "," + std::to_string(l.inliers) + "," +
         hex(l.rms);
}

// The detector's output on one scene, as "field=value" words.
std::string record(const std::string& label, const RowDetector& det, const RowEstimateResult& r)
{
  std::ostringstream o;
  o << label << " valid=" << r.valid << " left_valid=" << r.left_valid << " right_valid=" << r.right_valid
    << " lateral_error=" << hex(r.lateral_error) << " heading_error=" << hex(r.heading_error)
    << " left_distance=" << hex(r.left_distance) << " right_distance=" << hex(r.right_distance)
    << " left_angle=" << hex(r.left_angle) << " right_angle=" << hex(r.right_angle) << " row_width=" << hex(r.row_width)
    << " confidence=" << hex(r.confidence) << " end_of_row_distance=" << hex(r.end_of_row_distance)
    << " obstacle_distance=" << hex(r.obstacle_distance) << " unknown_distance=" << hex(r.unknown_distance)
    << " unknown_beams=" << r.unknown_beams << " left_line=" << lineText(r.left_line)
    << " right_line=" << lineText(r.right_line) << " centre_line=" << lineText(r.centre_line)
    << " learned_width=" << hex(det.learnedRowWidth()) << " candidates=" << det.candidates().size();
  for (std::size_t i = 0; i < det.candidates().size(); ++i)
  {
    // Hough candidates are unrefined: no inliers, no rms.
    const Line& l = det.candidates()[i];
    o << " candidate" << i << "=" << hex(l.angle) << "," << hex(l.offset) << "," << l.votes;
  }
  std::string failure = r.failure;
  for (char& ch : failure)
    if (ch == ' ')
      ch = '_';
  o << " failure=" << (failure.empty() ? "-" : failure);
  return o.str();
}

// The records of every scene through one detector per configuration: both
// Hough methods, with and without stamps, with a known and an unknown prior width.
std::vector<std::string> runAll()
{
  const std::vector<Scene> scenes = makeScenes();
  std::vector<std::string> out;
  for (HoughMethod m : { HoughMethod::Grid, HoughMethod::Polar })
    for (int stamped = 0; stamped < 2; ++stamped)
      for (double prior : { 3.0, 0.0 })
      {
        RowDetectorConfig c;
        c.finder.method = m;
        c.expected_row_width = prior;
        RowDetector det(c);
        const std::string run =
            houghMethodName(m) + (stamped ? "/stamped" : "/unstamped") + (prior > 0.0 ? "/prior" : "/no_prior");
        double t = 100.0;
        for (std::size_t k = 0; k < scenes.size(); ++k)
        {
          const Scene& s = scenes[k];
          t += s.dt;
          const RowEstimateResult& r = stamped ? det.detect(s.scan.view, s.laser, t) : det.detect(s.scan.view, s.laser);
          out.push_back(run + " " + std::to_string(k) + " " + record(s.label, det, r));
        }
      }
  return out;
}

std::vector<std::string> split(const std::string& line)
{
  std::vector<std::string> words;
  std::istringstream in(line);
  std::string w;
  while (in >> w)
    words.push_back(w);
  return words;
}
}  // namespace

TEST(RowDetectorGolden, OutputsEqualTheRecordedOnesFieldByField)
{
  const std::vector<std::string> now = runAll();
  if (const char* w = std::getenv("ROW_DETECTOR_GOLDEN_WRITE"))
  {
    if (std::string(w) == "1")
    {
      std::ofstream f(ROW_DETECTOR_GOLDEN);
      for (const std::string& l : now)
        f << l << "\n";
      ASSERT_TRUE(f.good()) << ROW_DETECTOR_GOLDEN;
      std::printf("wrote %zu records to %s\n", now.size(), ROW_DETECTOR_GOLDEN);
    }
  }
  std::ifstream f(ROW_DETECTOR_GOLDEN);
  ASSERT_TRUE(f.good()) << ROW_DETECTOR_GOLDEN;
  std::vector<std::string> golden;
  for (std::string l; std::getline(f, l);)
    golden.push_back(l);
  ASSERT_EQ(golden.size(), now.size());
  int valid = 0;
  int mismatches = 0;
  for (std::size_t i = 0; i < now.size(); ++i)
  {
    const std::vector<std::string> a = split(golden[i]);
    const std::vector<std::string> b = split(now[i]);
    ASSERT_EQ(a.size(), b.size()) << "record " << i << "\n  golden: " << golden[i] << "\n  now:    " << now[i];
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] != b[k] && ++mismatches <= 50)
        ADD_FAILURE() << a[0] << " scene " << a[1] << " (" << a[2] << "): golden " << a[k] << ", now " << b[k];
    valid += b[3] == "valid=1" ? 1 : 0;
  }
  EXPECT_EQ(mismatches, 0);
  // The sequence is mostly valid scans and exercises the invalid paths too.
  EXPECT_GT(valid, static_cast<int>(now.size()) * 2 / 3);
  EXPECT_LT(valid, static_cast<int>(now.size()));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
