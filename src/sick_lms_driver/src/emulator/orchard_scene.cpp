/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <cmath>
#include <limits>

#include "sick_lms_driver/emulator_options.h"

namespace sick_lms_driver
{

float OrchardScene::rayCast(double angle) const
{
  const double dx = std::cos(angle);
  const double dy = std::sin(angle);
  const double r2 = trunk_radius * trunk_radius;
  double best = std::numeric_limits<double>::infinity();
  for (int side = -1; side <= 1; side += 2)
  {
    const double cy = side * row_half_width;
    for (int k = -trees_per_side; k < trees_per_side; ++k)
    {
      const double cx = tree_offset + k * tree_spacing;
      // Ray/circle: distance along the ray to the closest approach, then back off by the chord half-length.
      const double t = cx * dx + cy * dy;
      if (t <= 0.0)
        continue;
      const double d2 = cx * cx + cy * cy - t * t;
      if (d2 > r2)
        continue;
      const double hit = t - std::sqrt(r2 - d2);
      if (hit > 0.0 && hit < best)
        best = hit;
    }
  }
  if (best > max_range)
    return std::numeric_limits<float>::infinity();
  return static_cast<float>(best);
}

void OrchardScene::fill(double angle_min, double increment, std::size_t n, float* ranges)
{
  for (std::size_t i = 0; i < n; ++i)
    ranges[i] = rayCast(angle_min + static_cast<double>(i) * increment);
}

}  // namespace sick_lms_driver
