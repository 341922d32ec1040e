/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/line_finder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace orchard_perception
{
bool parseHoughMethod(const std::string& name, HoughMethod* method)
{
  if (name == "grid_hough")
    *method = HoughMethod::Grid;
  else if (name == "polar_hough")
    *method = HoughMethod::Polar;
  else
    return false;
  return true;
}

std::string houghMethodName(HoughMethod method) { return method == HoughMethod::Grid ? "grid_hough" : "polar_hough"; }

std::string LineFinderConfig::validate() const
{
  const std::string g = grid.validate();
  if (!g.empty())
    return "grid: " + g;
  if (!std::isfinite(direction))
    return "direction must be finite";
  if (!std::isfinite(direction_range) || direction_range <= 0.0)
    return "direction_range must be > 0";
  if (!std::isfinite(theta_resolution) || theta_resolution <= 1e-5 || theta_resolution > 0.2)
    return "theta_resolution must be in (1e-5, 0.2] rad";
  if (!std::isfinite(rho_resolution) || rho_resolution < 0.0)
    return "rho_resolution must be >= 0";
  if (threshold < 2)
    return "threshold must be >= 2";
  if (!std::isfinite(nms_offset) || nms_offset < 0.0)
    return "nms_offset must be >= 0";
  if (!std::isfinite(nms_angle) || nms_angle < 0.0)
    return "nms_angle must be >= 0";
  if (max_lines < 1)
    return "max_lines must be >= 1";
  return std::string();
}

std::string RefineConfig::validate() const
{
  if (!std::isfinite(initial_gate) || initial_gate <= 0.0)
    return "initial_gate must be > 0";
  if (!std::isfinite(min_gate) || min_gate <= 0.0 || min_gate > initial_gate)
    return "min_gate must be in (0, initial_gate]";
  if (!std::isfinite(gate_sigmas) || gate_sigmas <= 0.0)
    return "gate_sigmas must be > 0";
  if (iterations < 1)
    return "iterations must be >= 1";
  if (min_inliers < 2)
    return "min_inliers must be >= 2";
  if (!std::isfinite(max_angle_change) || max_angle_change <= 0.0)
    return "max_angle_change must be > 0";
  return std::string();
}

namespace
{
struct Moments
{
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  double w = 0;
  void add(double x, double y, double wt)
  {
    n += 1;
    w += wt;
    sx += wt * x;
    sy += wt * y;
    sxx += wt * x * x;
    syy += wt * y * y;
    sxy += wt * x * y;
  }
  // Adds a run of points with a total weight of one point's.
  void merge(const Moments& r)
  {
    const double f = 1.0 / r.n;
    n += r.n;
    w += f * r.w;
    sx += f * r.sx;
    sy += f * r.sy;
    sxx += f * r.sxx;
    syy += f * r.syy;
    sxy += f * r.sxy;
  }
};

inline double rangeWeight(float range, double exponent)
{
  return exponent == 0.0 ? 1.0 : std::pow(static_cast<double>(range), exponent);
}

// Principal-axis (total least squares) line through the points' centroid.
Line fitMoments(const Moments& m)
{
  const double mx = m.sx / m.w;
  const double my = m.sy / m.w;
  const double cxx = m.sxx / m.w - mx * mx;
  const double cyy = m.syy / m.w - my * my;
  const double cxy = m.sxy / m.w - mx * my;
  Line l;
  l.angle = wrapLineAngle(0.5 * std::atan2(2.0 * cxy, cxx - cyy));
  l.offset = -std::sin(l.angle) * mx + std::cos(l.angle) * my;
  return l;
}
}  // namespace

Line refineLine(const std::vector<ScanPoint>& points, const Line& coarse, const RefineConfig& config,
                std::vector<float>* scratch)
{
  Line cur = coarse;
  double gate = config.initial_gate;
  const double k = config.surface_offset;
  bool fitted = false;
  for (int it = 0; it < config.iterations; ++it)
  {
    Moments m;
    Moments run;
    std::uint32_t last_beam = 0;
    float last_range = 0.0f;
    for (const ScanPoint& p : points)
    {
      if (!p.in_grid)
        continue;
      const double px = p.x + k * p.ux;
      const double py = p.y + k * p.uy;
      if (std::fabs(signedDistance(cur, px, py)) > gate)
        continue;
      const double wt = rangeWeight(p.range, config.range_weight_exponent);
      if (!config.object_weighting)
      {
        m.add(px, py, wt);
        continue;
      }
      // Consecutive beams on one object (a trunk) form a run that counts as
      // one observation, so near trunks hit by many beams do not dominate.
      if (run.n > 0 && (p.beam != last_beam + 1 || std::fabs(p.range - last_range) > config.object_gap))
      {
        m.merge(run);
        run = Moments();
      }
      run.add(px, py, wt);
      last_beam = p.beam;
      last_range = p.range;
    }
    if (run.n > 0)
      m.merge(run);
    if (m.n < config.min_inliers)
      break;
    Line next = fitMoments(m);
    if (std::fabs(wrapLineAngle(next.angle - coarse.angle)) > config.max_angle_change)
      break;
    // Keep the coarse line's sense so offsets stay comparable.
    cur.angle = next.angle;
    cur.offset = next.offset;
    fitted = true;

    scratch->clear();
    for (const ScanPoint& p : points)
    {
      if (!p.in_grid)
        continue;
      const double d = std::fabs(signedDistance(cur, p.x + k * p.ux, p.y + k * p.uy));
      if (d <= gate)
        scratch->push_back(static_cast<float>(d));
    }
    if (scratch->empty())
      break;
    auto mid = scratch->begin() + static_cast<std::ptrdiff_t>(scratch->size() / 2);
    std::nth_element(scratch->begin(), mid, scratch->end());
    const double sigma = 1.4826 * static_cast<double>(*mid);
    const double next_gate = std::min(config.initial_gate, std::max(config.min_gate, config.gate_sigmas * sigma));
    if (next_gate == gate && it > 0)
      break;
    gate = next_gate;
  }
  if (!fitted)
  {
    Line out = coarse;
    out.inliers = 0;
    out.rms = 0.0;
    return out;
  }
  // Final fit over the inliers of the last gate, each return counted once:
  // the object weighting only chose which points belong to the row.
  Moments fin;
  for (const ScanPoint& p : points)
  {
    if (!p.in_grid)
      continue;
    const double px = p.x + k * p.ux;
    const double py = p.y + k * p.uy;
    if (std::fabs(signedDistance(cur, px, py)) <= gate)
      fin.add(px, py, rangeWeight(p.range, config.range_weight_exponent));
  }
  if (fin.n >= config.min_inliers)
  {
    const Line next = fitMoments(fin);
    if (std::fabs(wrapLineAngle(next.angle - coarse.angle)) <= config.max_angle_change)
    {
      cur.angle = next.angle;
      cur.offset = next.offset;
    }
  }
  int n = 0;
  double ss = 0.0;
  for (const ScanPoint& p : points)
  {
    if (!p.in_grid)
      continue;
    const double d = signedDistance(cur, p.x + k * p.ux, p.y + k * p.uy);
    if (std::fabs(d) <= gate)
    {
      ++n;
      ss += d * d;
    }
  }
  cur.inliers = n;
  cur.rms = n > 0 ? std::sqrt(ss / n) : 0.0;
  return cur;
}

LineExtent lineExtent(const std::vector<ScanPoint>& points, const Line& l, double gate)
{
  LineExtent e;
  e.along_min = std::numeric_limits<double>::infinity();
  e.along_max = -std::numeric_limits<double>::infinity();
  for (const ScanPoint& p : points)
  {
    if (!p.in_grid || std::fabs(signedDistance(l, p.x, p.y)) > gate)
      continue;
    const double t = alongLine(l, p.x, p.y);
    e.along_min = std::min(e.along_min, t);
    e.along_max = std::max(e.along_max, t);
  }
  return e;
}

LineFinder::LineFinder(const LineFinderConfig& config) : config_(config), rasterizer_(config.grid)
{
  const std::string err = config_.validate();
  if (!err.empty())
    throw std::invalid_argument("LineFinderConfig: " + err);
  if (config_.rho_resolution == 0.0)
    config_.rho_resolution = config_.grid.cell_size;
  cv_lines_.reserve(256);
  raw_.reserve(512);
  order_.reserve(512);
  lines_.reserve(static_cast<std::size_t>(config_.max_lines));
  scratch_.reserve(2048);
}

void LineFinder::voteGrid()
{
  const GridConfig& g = config_.grid;
  const double cell = g.cell_size;
  const double rho_px = config_.rho_resolution / cell;
  const double h = config_.direction_range;
  // Image angle t of a line with reference direction a is pi/2 - a (mod pi),
  // because image rows run towards -y.
  double t_lo = 0.0;
  double t_hi = M_PI;
  bool split = false;
  if (h < M_PI_2 - 1e-6)
  {
    t_lo = std::fmod(M_PI_2 - config_.direction - h, M_PI);
    if (t_lo < 0.0)
      t_lo += M_PI;
    t_hi = t_lo + 2.0 * h;
    split = t_hi > M_PI;
  }
  auto convert = [&](const std::vector<cv::Vec3f>& in)
  {
    for (const cv::Vec3f& v : in)
    {
      const double rho = v[0];
      const double t = v[1];
      const double ct = std::cos(t);
      const double st = std::sin(t);
      // Pixel (col,row) centres are at x = x_min + (col+0.5) c, y = y_max - (row+0.5) c,
      // so rho_px * c = x cos t - y sin t - x_min cos t + y_max sin t - c/2 (cos t + sin t).
      NormalLine n;
      n.theta = -t;
      n.r = rho * cell + g.x_min * ct - g.y_max * st + 0.5 * cell * (ct + st);
      Line l = fromNormalForm(n);
      l.votes = static_cast<int>(v[2]);
      raw_.push_back(l);
    }
  };
  const cv::Mat& grid = rasterizer_.grid();
  if (!split)
  {
    cv::HoughLines(grid, cv_lines_, rho_px, config_.theta_resolution, config_.threshold, 0, 0, t_lo,
                   std::min(t_hi, M_PI));
    convert(cv_lines_);
  }
  else
  {
    cv::HoughLines(grid, cv_lines_, rho_px, config_.theta_resolution, config_.threshold, 0, 0, t_lo, M_PI);
    convert(cv_lines_);
    cv::HoughLines(grid, cv_lines_, rho_px, config_.theta_resolution, config_.threshold, 0, 0, 0.0, t_hi - M_PI);
    convert(cv_lines_);
  }
}

void LineFinder::votePolar(const Pose2D& laser_in_ref)
{
  const GridConfig& g = config_.grid;
  const double h = std::min(config_.direction_range, M_PI_2);
  const double span = h >= M_PI_2 - 1e-6 ? M_PI - config_.theta_resolution : 2.0 * h;
  if (!polar_table_valid_ || laser_in_ref.yaw != polar_yaw_)
  {
    // Laser-frame normal angles: the reference normal (direction + pi/2) minus the mount yaw.
    polar_theta0_ = config_.direction + M_PI_2 - h - laser_in_ref.yaw;
    polar_num_theta_ = static_cast<int>(std::floor(span / config_.theta_resolution + 1e-9)) + 1;
    theta_cos_.resize(static_cast<std::size_t>(polar_num_theta_));
    theta_sin_.resize(static_cast<std::size_t>(polar_num_theta_));
    for (int j = 0; j < polar_num_theta_; ++j)
    {
      const double th = polar_theta0_ + j * config_.theta_resolution;
      theta_cos_[static_cast<std::size_t>(j)] = static_cast<float>(std::cos(th));
      theta_sin_[static_cast<std::size_t>(j)] = static_cast<float>(std::sin(th));
    }
    polar_yaw_ = laser_in_ref.yaw;
    polar_table_valid_ = true;
  }
  // Only grid returns vote, so both methods see the same region; |r| is
  // bounded by the farthest grid corner from the laser.
  double rmax = 0.0;
  for (double x : { g.x_min, g.x_max })
    for (double y : { g.y_min, g.y_max })
      rmax = std::max(rmax, std::hypot(x - laser_in_ref.x, y - laser_in_ref.y));
  polar_rho_max_ = rmax;
  const double inv_res = 1.0 / config_.rho_resolution;
  polar_num_rho_ = static_cast<int>(std::ceil(2.0 * rmax * inv_res)) + 1;
  const int stride = polar_num_rho_ + 2;
  accumulator_.assign(static_cast<std::size_t>((polar_num_theta_ + 2) * stride), 0);

  const std::vector<float>& bc = rasterizer_.beamCos();
  const std::vector<float>& bs = rasterizer_.beamSin();
  const float off = static_cast<float>(rmax * inv_res) + 0.5f;
  const float inv = static_cast<float>(inv_res);
  for (const ScanPoint& p : rasterizer_.points())
  {
    if (!p.in_grid)
      continue;
    const float dc = p.range * bc[p.beam];
    const float ds = p.range * bs[p.beam];
    int* row = accumulator_.data() + stride + 1;
    for (int j = 0; j < polar_num_theta_; ++j, row += stride)
    {
      // Eq. (3): r = d cos(phi - theta) = d cos(phi) cos(theta) + d sin(phi) sin(theta).
      const float r = dc * theta_cos_[static_cast<std::size_t>(j)] + ds * theta_sin_[static_cast<std::size_t>(j)];
      const int k = static_cast<int>(r * inv + off);
      if (k >= 0 && k < polar_num_rho_)
        ++row[k];
    }
  }
  for (int j = 0; j < polar_num_theta_; ++j)
  {
    const int* row = accumulator_.data() + (j + 1) * stride + 1;
    for (int k = 0; k < polar_num_rho_; ++k)
    {
      const int v = row[k];
      // Local maximum with ties broken one way, as cv::HoughLines does.
      if (v >= config_.threshold && v > row[k - 1] && v >= row[k + 1] && v > row[k - stride] && v >= row[k + stride])
      {
        NormalLine n;
        n.theta = polar_theta0_ + j * config_.theta_resolution;
        n.r = (k - rmax * inv_res) * config_.rho_resolution;
        Line l = transformLine(fromNormalForm(n), laser_in_ref);
        l.votes = v;
        raw_.push_back(l);
      }
    }
  }
}

void LineFinder::suppress()
{
  // Most votes first, ties in the order found (what a stable sort gives):
  // keys (fewer votes higher, then the index) sorted in place, where
  // std::stable_sort would allocate a buffer.
  order_.resize(raw_.size());
  for (std::size_t i = 0; i < order_.size(); ++i)
    order_[i] = (static_cast<std::uint64_t>(0x7fffffff - raw_[i].votes) << 32) | i;
  std::sort(order_.begin(), order_.end());
  lines_.clear();
  for (std::uint64_t key : order_)
  {
    const Line& c = raw_[static_cast<std::size_t>(key & 0xffffffffu)];
    bool keep = true;
    for (const Line& k : lines_)
    {
      const double da = c.angle - k.angle;
      const double dw = wrapLineAngle(da);
      // Lines near +-pi/2 may be stored with opposite senses; compare like with like.
      const double other = std::cos(da) < 0.0 ? -c.offset : c.offset;
      if (std::fabs(dw) < config_.nms_angle && std::fabs(other - k.offset) < config_.nms_offset)
      {
        keep = false;
        break;
      }
    }
    if (keep)
    {
      lines_.push_back(c);
      if (static_cast<int>(lines_.size()) >= config_.max_lines)
        break;
    }
  }
}

const std::vector<Line>& LineFinder::findLines(const ScanView& scan, const Pose2D& laser_in_ref)
{
  raw_.clear();
  lines_.clear();
  rasterizer_.rasterize(scan, laser_in_ref);
  if (rasterizer_.inGridCount() < static_cast<std::size_t>(config_.threshold))
    return lines_;
  if (config_.method == HoughMethod::Grid)
    voteGrid();
  else
    votePolar(laser_in_ref);
  suppress();
  return lines_;
}

const std::vector<Line>& LineFinder::findRefinedLines(const ScanView& scan, const Pose2D& laser_in_ref,
                                                      const RefineConfig& refine)
{
  findLines(scan, laser_in_ref);
  for (Line& l : lines_)
    l = refineLine(rasterizer_.points(), l, refine, &scratch_);
  return lines_;
}

}  // namespace orchard_perception
