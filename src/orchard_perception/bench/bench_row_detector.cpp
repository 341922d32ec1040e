/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Times the whole RowDetector::detect() call (rasterise, Hough, selection,
// refinement, end of row, obstacle) on synthetic two-row scans, pinned to one
// core. The figures are the calling thread's CPU time per call, so time the
// scheduler gives to other processes on a shared machine is not counted; the
// wall-clock percentiles go to stderr.
// stdout: "name value us" lines; everything else on stderr.
// --dump DIR writes one scan's points, grid cells and lines as CSV (for doc/make_figure.py).
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "orchard_perception/row_detector.h"
#include "../test/synthetic_orchard.h"

using orchard_perception::HoughMethod;
using orchard_perception::RowDetector;
using orchard_perception::RowDetectorConfig;
using orchard_perception::ScanView;
namespace syn = orchard_perception::synthetic;

namespace
{
using syn::Scan;

std::vector<Scan> makeScans(double resolution_deg, int n, std::mt19937* rng, syn::ScanParams* sp_out)
{
  std::vector<Scan> scans(static_cast<std::size_t>(n));
  std::uniform_real_distribution<double> off(-0.5, 0.5);
  std::uniform_real_distribution<double> hd(-0.15, 0.15);
  syn::ScanParams sp;
  sp.resolution = resolution_deg * M_PI / 180.0;
  sp.noise = 0.025;
  for (Scan& s : scans)
  {
    syn::LaneParams lp;
    lp.lateral = off(*rng);
    lp.heading = hd(*rng);
    lp.row_width = 3.0;
    lp.jitter = 0.03;
    lp.missing_prob = 0.1;
    const auto circles = syn::makeLane(lp, rng);
    syn::castScan(circles, sp, rng, &s.ranges, &s.view);
  }
  *sp_out = sp;
  return scans;
}

void bench(const char* name, HoughMethod method, double resolution_deg, int iterations)
{
  std::mt19937 rng(42);
  syn::ScanParams sp;
  const std::vector<Scan> scans = makeScans(resolution_deg, 64, &rng, &sp);
  RowDetectorConfig c;
  c.finder.method = method;
  RowDetector det(c);
  std::vector<double> us(static_cast<std::size_t>(iterations));
  std::vector<double> wall(static_cast<std::size_t>(iterations));
  int valid = 0;
  for (int i = 0; i < 500; ++i)
    det.detect(scans[static_cast<std::size_t>(i) % scans.size()].view, sp.laser);
  for (int i = 0; i < iterations; ++i)
  {
    const Scan& s = scans[static_cast<std::size_t>(i) % scans.size()];
    timespec c0, c1;
    const auto t0 = std::chrono::steady_clock::now();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    const auto& r = det.detect(s.view, sp.laser);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    const auto t1 = std::chrono::steady_clock::now();
    valid += r.valid ? 1 : 0;
    us[static_cast<std::size_t>(i)] = (c1.tv_sec - c0.tv_sec) * 1e6 + (c1.tv_nsec - c0.tv_nsec) * 1e-3;
    wall[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  std::sort(us.begin(), us.end());
  std::sort(wall.begin(), wall.end());
  const auto pct = [](const std::vector<double>& v, int p) { return v[std::min(v.size() - 1, v.size() * p / 100)]; };
  std::printf("row_detector_us_p50_%s %.1f us\n", name, pct(us, 50));
  std::printf("row_detector_us_p99_%s %.1f us\n", name, pct(us, 99));
  std::fprintf(stderr, "%s: %d iterations, %d valid; thread CPU time max %.1f us; wall clock p50 %.1f p99 %.1f us\n",
               name, iterations, valid, us.back(), pct(wall, 50), pct(wall, 99));
}

int dump(const std::string& dir)
{
  std::mt19937 rng(3);
  syn::LaneParams lp;
  lp.lateral = 0.35;
  lp.heading = 6.0 * M_PI / 180.0;
  lp.row_width = 3.0;
  lp.jitter = 0.03;
  lp.missing_prob = 0.1;
  lp.canopy_prob = 0.2;
  lp.clutter = 6;
  syn::ScanParams sp;
  sp.resolution = 0.5 * M_PI / 180.0;
  sp.noise = 0.025;
  const Scan s = syn::castLane(lp, sp, &rng);
  RowDetector det;
  const auto& r = det.detect(s.view, sp.laser);
  const auto& ras = det.lineFinder().rasterizer();
  FILE* f = std::fopen((dir + "/points.csv").c_str(), "w");
  if (f == nullptr)
    return 1;
  std::fprintf(f, "x,y\n");
  for (const auto& p : ras.points())
    std::fprintf(f, "%.4f,%.4f\n", p.x, p.y);
  std::fclose(f);
  f = std::fopen((dir + "/cells.csv").c_str(), "w");
  std::fprintf(f, "x,y\n");
  for (int row = 0; row < ras.rows(); ++row)
    for (int col = 0; col < ras.cols(); ++col)
      if (ras.grid().at<unsigned char>(row, col))
        std::fprintf(f, "%.4f,%.4f\n", ras.cellCentreX(col), ras.cellCentreY(row));
  std::fclose(f);
  f = std::fopen((dir + "/lines.csv").c_str(), "w");
  std::fprintf(f, "kind,angle,offset,votes\n");
  for (const auto& l : det.candidates())
    std::fprintf(f, "candidate,%.6f,%.6f,%d\n", l.angle, l.offset, l.votes);
  if (r.left_valid)
    std::fprintf(f, "left,%.6f,%.6f,%d\n", r.left_line.angle, r.left_line.offset, r.left_line.votes);
  if (r.right_valid)
    std::fprintf(f, "right,%.6f,%.6f,%d\n", r.right_line.angle, r.right_line.offset, r.right_line.votes);
  if (r.valid)
    std::fprintf(f, "centre,%.6f,%.6f,0\n", r.centre_line.angle, r.centre_line.offset);
  std::fprintf(f, "truth,%.6f,%.6f,0\n", lp.heading, lp.lateral);
  std::fprintf(f, "laser,%.6f,%.6f,%.6f\n", sp.laser.x, sp.laser.y, sp.laser.yaw);
  std::fclose(f);
  std::fprintf(stderr, "valid %d lateral %.3f (truth %.3f) heading %.2f deg (truth %.2f) width %.2f\n", r.valid,
               r.lateral_error, lp.lateral, r.heading_error * 180 / M_PI, lp.heading * 180 / M_PI, r.row_width);
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc == 3 && std::strcmp(argv[1], "--dump") == 0)
    return dump(argv[2]);
  int iterations = 5000;
  if (argc == 3 && std::strcmp(argv[1], "--iterations") == 0)
    iterations = std::max(100, std::atoi(argv[2]));
  // One core, as the detector runs on the tractor.
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(0, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0)
    std::fprintf(stderr, "could not pin to CPU 0; timing on any core\n");
  bench("181_grid", HoughMethod::Grid, 1.0, iterations);
  bench("181_polar", HoughMethod::Polar, 1.0, iterations);
  bench("721_grid", HoughMethod::Grid, 0.25, iterations);
  bench("721_polar", HoughMethod::Polar, 0.25, iterations);
  return 0;
}
