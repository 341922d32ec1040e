/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/scan_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace orchard_perception
{
std::string GridConfig::validate() const
{
  if (!std::isfinite(cell_size) || cell_size <= 0.0)
    return "cell_size must be > 0";
  if (!std::isfinite(x_min) || !std::isfinite(x_max) || x_max <= x_min)
    return "x_max must be > x_min";
  if (!std::isfinite(y_min) || !std::isfinite(y_max) || y_max <= y_min)
    return "y_max must be > y_min";
  const double cells = std::ceil((x_max - x_min) / cell_size) * std::ceil((y_max - y_min) / cell_size);
  if (cells > 4.0e6)
    return "grid larger than 4e6 cells (cell_size too small for the extent)";
  return std::string();
}

ScanRasterizer::ScanRasterizer(const GridConfig& config) : config_(config)
{
  const std::string err = config_.validate();
  if (!err.empty())
    throw std::invalid_argument("GridConfig: " + err);
  const int cols = static_cast<int>(std::ceil((config_.x_max - config_.x_min) / config_.cell_size - 1e-9));
  const int rows = static_cast<int>(std::ceil((config_.y_max - config_.y_min) / config_.cell_size - 1e-9));
  grid_ = cv::Mat::zeros(rows, cols, CV_8U);
  points_.reserve(2048);
}

void BeamTable::update(const ScanView& scan)
{
  if (scan.count == count_ && scan.angle_min == angle_min_ && scan.angle_increment == angle_increment_)
    return;
  cos_.resize(scan.count);
  sin_.resize(scan.count);
  for (std::size_t i = 0; i < scan.count; ++i)
  {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    cos_[i] = static_cast<float>(std::cos(a));
    sin_[i] = static_cast<float>(std::sin(a));
  }
  count_ = scan.count;
  angle_min_ = scan.angle_min;
  angle_increment_ = scan.angle_increment;
}

const cv::Mat& ScanRasterizer::rasterize(const ScanView& scan, const Pose2D& laser_in_ref)
{
  // The grid is one continuous block (Mat::zeros); cv::Mat::setTo would
  // allocate a temporary for its value on every call.
  std::memset(grid_.data, 0, grid_.total() * grid_.elemSize());
  points_.clear();
  in_grid_count_ = 0;
  if (scan.ranges == nullptr || scan.count == 0 || !std::isfinite(scan.angle_min) ||
      !std::isfinite(scan.angle_increment))
    return grid_;
  beams_.update(scan);
  const std::vector<float>& bc = beams_.cos();
  const std::vector<float>& bs = beams_.sin();

  const float c = static_cast<float>(std::cos(laser_in_ref.yaw));
  const float s = static_cast<float>(std::sin(laser_in_ref.yaw));
  const float tx = static_cast<float>(laser_in_ref.x);
  const float ty = static_cast<float>(laser_in_ref.y);
  const float inv_cell = static_cast<float>(1.0 / config_.cell_size);
  const float x0 = static_cast<float>(config_.x_min);
  const float y1 = static_cast<float>(config_.y_max);
  const float rmin = static_cast<float>(std::isfinite(scan.range_min) ? scan.range_min : 0.0);
  const float rmax = static_cast<float>(std::isnan(scan.range_max) ? INFINITY : scan.range_max);
  const int rows = grid_.rows;
  const int cols = grid_.cols;

  for (std::size_t i = 0; i < scan.count; ++i)
  {
    const float d = scan.ranges[i];
    // REP 117: NaN / +-Inf carry no position; out-of-limits values are invalid.
    if (!std::isfinite(d) || d < rmin || d > rmax)
      continue;
    const float lx = d * bc[i];
    const float ly = d * bs[i];
    ScanPoint p;
    p.x = c * lx - s * ly + tx;
    p.y = s * lx + c * ly + ty;
    p.range = d;
    p.ux = c * bc[i] - s * bs[i];
    p.uy = s * bc[i] + c * bs[i];
    p.beam = static_cast<std::uint32_t>(i);
    const float fc = (p.x - x0) * inv_cell;
    const float fr = (y1 - p.y) * inv_cell;
    p.in_grid = fc >= 0.0f && fr >= 0.0f && fc < static_cast<float>(cols) && fr < static_cast<float>(rows);
    if (p.in_grid)
    {
      const int col = std::min(static_cast<int>(fc), cols - 1);
      const int row = std::min(static_cast<int>(fr), rows - 1);
      grid_.ptr<std::uint8_t>(row)[col] = 255;
      ++in_grid_count_;
    }
    points_.push_back(p);
  }
  return grid_;
}

}  // namespace orchard_perception
