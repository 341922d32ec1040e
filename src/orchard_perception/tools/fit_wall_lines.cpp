/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// fit_wall_lines: the strongest straight line in each LaserScan of a bag, for
// the wall calibration (calibrate_lms --bag). Uses the row detector's Hough
// line finder in the laser frame, refined by least squares.
//
//   fit_wall_lines [--topic scan] [--max-range 15] [--cell 0.05]
//                  [--method grid_hough|polar_hough] [--min-inliers 20] BAG
//
// stdout: CSV "stamp,e,kappa_deg,votes,inliers,rms", one row per scan with a
// line: header stamp (s), perpendicular distance from the scanner centre to
// the line (m), the line's direction CCW from the scanner's forward axis in
// [0, 180) deg, the Hough votes, the refinement's inliers and RMS (m).
// A summary goes to stderr. Bad arguments or an unreadable bag: one line on
// stderr, exit status 2.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>

#include "orchard_perception/line_finder.h"

namespace
{
struct Options
{
  std::string bag;
  std::string topic = "scan";
  double max_range = 15.0;  // m, returns beyond are ignored
  double cell = 0.05;       // m, Hough grid cell
  std::string method = "grid_hough";
  int min_inliers = 20;  // a line with fewer refined inliers is not a wall
};

int usage(const std::string& why)
{
  std::fprintf(stderr,
               "fit_wall_lines: error: %s (usage: fit_wall_lines [--topic T] [--max-range M] "
               "[--cell M] [--method grid_hough|polar_hough] [--min-inliers N] BAG)\n",
               why.c_str());
  return 2;
}

bool parseDouble(const char* text, double* out)
{
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out);
}
}  // namespace

int main(int argc, char** argv)
{
  Options opt;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if ((a == "--topic" || a == "--max-range" || a == "--cell" || a == "--method" || a == "--min-inliers") &&
        !has_value)
      return usage(a + " needs a value");
    if (a == "--topic")
      opt.topic = argv[++i];
    else if (a == "--max-range")
    {
      if (!parseDouble(argv[++i], &opt.max_range) || opt.max_range <= 0.0)
        return usage("--max-range must be a positive number");
    }
    else if (a == "--cell")
    {
      if (!parseDouble(argv[++i], &opt.cell) || opt.cell <= 0.0)
        return usage("--cell must be a positive number");
    }
    else if (a == "--method")
      opt.method = argv[++i];
    else if (a == "--min-inliers")
    {
      double v = 0.0;
      if (!parseDouble(argv[++i], &v) || v < 3.0)
        return usage("--min-inliers must be a number >= 3");
      opt.min_inliers = static_cast<int>(v);
    }
    else if (!a.empty() && a[0] == '-')
      return usage("unknown option " + a);
    else if (opt.bag.empty())
      opt.bag = a;
    else
      return usage("more than one bag given");
  }
  if (opt.bag.empty())
    return usage("no bag given");

  orchard_perception::LineFinderConfig config;
  if (!orchard_perception::parseHoughMethod(opt.method, &config.method))
    return usage("--method must be grid_hough or polar_hough");
  // The laser frame is the reference: the wall may be anywhere ahead.
  config.grid.cell_size = opt.cell;
  config.grid.x_min = -opt.max_range;
  config.grid.x_max = opt.max_range;
  config.grid.y_min = -opt.max_range;
  config.grid.y_max = opt.max_range;
  config.direction = M_PI_2;
  config.direction_range = M_PI_2;  // every direction
  config.max_lines = 1;
  config.threshold = 10;
  orchard_perception::RefineConfig refine;
  refine.initial_gate = 3.0 * opt.cell;
  refine.min_gate = 0.02;

  try
  {
    orchard_perception::LineFinder finder(config);
    rosbag::Bag bag;
    bag.open(opt.bag, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(opt.topic));
    std::vector<float> ranges;
    std::size_t scans = 0;
    std::size_t found = 0;
    std::printf("stamp,e,kappa_deg,votes,inliers,rms\n");
    for (const rosbag::MessageInstance& m : view)
    {
      sensor_msgs::LaserScan::ConstPtr scan = m.instantiate<sensor_msgs::LaserScan>();
      if (!scan)
      {
        std::fprintf(stderr, "fit_wall_lines: error: %s on %s is %s, expected sensor_msgs/LaserScan\n", opt.bag.c_str(),
                     opt.topic.c_str(), m.getDataType().c_str());
        return 2;
      }
      ++scans;
      orchard_perception::ScanView sv;
      sv.ranges = scan->ranges.data();
      sv.count = scan->ranges.size();
      sv.angle_min = scan->angle_min;
      sv.angle_increment = scan->angle_increment;
      sv.range_min = scan->range_min;
      sv.range_max = std::min<double>(scan->range_max, opt.max_range);
      const std::vector<orchard_perception::Line>& lines =
          finder.findRefinedLines(sv, orchard_perception::Pose2D(), refine);
      if (lines.empty() || lines.front().inliers < opt.min_inliers)
        continue;
      const orchard_perception::Line& l = lines.front();
      // Line direction in (-pi/2, pi/2] -> [0, 180) deg.
      double kappa = l.angle < 0.0 ? l.angle + M_PI : l.angle;
      if (kappa >= M_PI)
        kappa -= M_PI;
      const double stamp = scan->header.stamp.isZero() ? m.getTime().toSec() : scan->header.stamp.toSec();
      std::printf("%.6f,%.5f,%.5f,%d,%d,%.5f\n", stamp, std::fabs(l.offset), kappa * 180.0 / M_PI, l.votes, l.inliers,
                  l.rms);
      ++found;
    }
    bag.close();
    std::fprintf(stderr, "fit_wall_lines: %zu scans on %s, %zu with a wall line\n", scans, opt.topic.c_str(), found);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "fit_wall_lines: error: %s: %s\n", opt.bag.c_str(), e.what());
    return 2;
  }
  return 0;
}
