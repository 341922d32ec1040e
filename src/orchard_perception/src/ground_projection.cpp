/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/ground_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "orchard_perception/config_check.h"

namespace orchard_perception
{
std::string GroundConfig::validate() const
{
  return ConfigCheck()
      .atLeast({ { "ground_clearance", ground_clearance },
                 { "ground_angle_tolerance", ground_angle_tolerance },
                 { "ground_min_range", ground_min_range } },
               0.0)
      .greater("ground_time_constant", ground_time_constant, 0.0)
      .error();
}

Mount3D Mount3D::fromRpy(double x, double y, double z, double roll, double pitch, double yaw)
{
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mount3D m;
  m.t = { { x, y, z } };
  m.r = { { cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,  //
            -sp, cp * sr, cp * cr } };
  return m;
}

bool Mount3D::level() const
{
  // The laser's x and y axes (the scan plane) have no vertical part.
  return std::fabs(r[6]) < 1e-9 && std::fabs(r[7]) < 1e-9;
}

namespace
{
// Row-major 3x3 products.
using Mat3 = std::array<double, 9>;
using Vec3 = std::array<double, 3>;

Mat3 mul(const Mat3& a, const Mat3& b)
{
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return c;
}

Vec3 mul(const Mat3& a, const Vec3& v)
{
  return { { a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
             a[6] * v[0] + a[7] * v[1] + a[8] * v[2] } };
}

// Ry(pitch) Rx(roll): base_link's axes in its gravity-levelled frame (yaw 0).
Mat3 levelling(double roll, double pitch) { return Mount3D::fromRpy(0.0, 0.0, 0.0, roll, pitch, 0.0).r; }
}  // namespace

GroundProjection::GroundProjection(const GroundConfig& config) : config_(validated(config, "GroundConfig"))
{
  ranges_.reserve(1024);
}

namespace
{
// The chassis' upward axis in the yaw-fixed frame: Rz(yaw) Ry(pitch) Rx(roll) e_z.
std::array<double, 3> upAxis(double roll, double pitch, double yaw)
{
  const Mount3D m = Mount3D::fromRpy(0.0, 0.0, 0.0, roll, pitch, yaw);
  return { { m.r[2], m.r[5], m.r[8] } };
}

// A yaw-fixed vector seen from heading yaw (Rz(-yaw) v).
std::array<double, 3> toHeading(const std::array<double, 3>& v, double yaw)
{
  const double c = std::cos(yaw), s = std::sin(yaw);
  return { { c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2] } };
}
}  // namespace

void GroundProjection::addAttitude(double roll, double pitch, double yaw, double stamp)
{
  if (!std::isfinite(roll) || !std::isfinite(pitch) || !std::isfinite(yaw) || !std::isfinite(stamp))
    return;
  const std::array<double, 3> up = upAxis(roll, pitch, yaw);
  if (!have_plane_ || stamp < last_stamp_)
  {
    normal_ = up;
    have_plane_ = true;
  }
  else
  {
    const double a = 1.0 - std::exp(-(stamp - last_stamp_) / config_.ground_time_constant);
    double n2 = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      normal_[static_cast<std::size_t>(i)] +=
          a * (up[static_cast<std::size_t>(i)] - normal_[static_cast<std::size_t>(i)]);
      n2 += normal_[static_cast<std::size_t>(i)] * normal_[static_cast<std::size_t>(i)];
    }
    const double inv = 1.0 / std::sqrt(n2);
    for (double& v : normal_)
      v *= inv;
  }
  last_yaw_ = yaw;
  last_stamp_ = stamp;
}

double GroundProjection::groundRoll() const
{
  // The third column of Ry(pitch) Rx(roll) is (sin p cos r, -sin r, cos p cos r).
  return std::asin(std::max(-1.0, std::min(1.0, -toHeading(normal_, last_yaw_)[1])));
}

double GroundProjection::groundPitch() const
{
  const std::array<double, 3> n = toHeading(normal_, last_yaw_);
  return std::atan2(n[0], n[2]);
}

void GroundProjection::reset()
{
  have_plane_ = false;
  normal_ = { { 0.0, 0.0, 1.0 } };
  last_yaw_ = 0.0;
  last_stamp_ = 0.0;
}

ScanView GroundProjection::project(const ScanView& scan, const Mount3D& mount, bool with_attitude, double roll,
                                   double pitch, double yaw, Pose2D* laser_in_ref)
{
  ground_ = near_ground_ = 0;
  with_attitude = with_attitude && std::isfinite(roll) && std::isfinite(pitch) && std::isfinite(yaw);
  if (!with_attitude && mount.level())
  {
    laser_in_ref->x = mount.t[0];
    laser_in_ref->y = mount.t[1];
    laser_in_ref->yaw = std::atan2(mount.r[3], mount.r[0]);
    return scan;
  }
  const Mat3 lev = with_attitude ? levelling(roll, pitch) : levelling(0.0, 0.0);
  const Mat3 a = mul(lev, mount.r);
  const Vec3 o = mul(lev, mount.t);
  // The ground plane's upward normal in the levelled frame; without an
  // attitude the chassis stands level on level ground.
  Vec3 n{ { 0.0, 0.0, 1.0 } };
  if (with_attitude)
    n = have_plane_ ? toHeading(normal_, yaw) : Vec3{ { lev[2], lev[5], lev[8] } };
  laser_in_ref->x = o[0];
  laser_in_ref->y = o[1];
  laser_in_ref->yaw = std::atan2(a[3], a[0]);

  ScanView out = scan;
  if (scan.ranges == nullptr || scan.count == 0 || !std::isfinite(scan.angle_min) ||
      !std::isfinite(scan.angle_increment))
    return out;
  beams_.update(scan);
  const std::vector<float>& bc = beams_.cos();
  const std::vector<float>& bs = beams_.sin();
  ranges_.resize(scan.count);

  const double clearance = config_.ground_clearance;
  const double h0 = n[0] * o[0] + n[1] * o[1] + n[2] * o[2];  // the laser's height above the ground plane
  const double ka = n[0] * a[0] + n[1] * a[3] + n[2] * a[6];  // height gained per m along the laser's x
  const double kb = n[0] * a[1] + n[1] * a[4] + n[2] * a[7];  // ... and along its y
  const float rmin = static_cast<float>(std::isfinite(scan.range_min) ? scan.range_min : 0.0);
  const float rmax = static_cast<float>(std::isnan(scan.range_max) ? INFINITY : scan.range_max);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < scan.count; ++i)
  {
    const float d = scan.ranges[i];
    if (!std::isfinite(d) || d < rmin || d > rmax)
    {
      ranges_[i] = d;  // not a return: as it came
      continue;
    }
    const double c = bc[i];
    const double s = bs[i];
    const double ux = a[0] * c + a[1] * s;
    const double uy = a[3] * c + a[4] * s;
    const double horizontal = std::sqrt(ux * ux + uy * uy);
    const double height = h0 + d * (ka * c + kb * s);
    const double r = d * horizontal;
    if (height < clearance + r * config_.ground_angle_tolerance)
    {
      if (r >= config_.ground_min_range)
      {
        ranges_[i] = INFINITY;
        ++ground_;
        continue;
      }
      ++near_ground_;  // kept: what is this near is seen as it would be without the projection
    }
    ranges_[i] = horizontal > 1e-3 ? static_cast<float>(r) : nan;
  }
  out.ranges = ranges_.data();

  // The horizon: the plane's height above the clearance as a function of the
  // reference frame's (x, y), through the inverse of the plane's horizontal map.
  const double det = a[0] * a[4] - a[1] * a[3];
  if (std::fabs(det) > 1e-6)
  {
    out.ground_cx = (ka * a[4] - kb * a[3]) / det;
    out.ground_cy = (-ka * a[1] + kb * a[0]) / det;
    out.ground_c = h0 - clearance - out.ground_cx * o[0] - out.ground_cy * o[1];
  }
  return out;
}

}  // namespace orchard_perception
