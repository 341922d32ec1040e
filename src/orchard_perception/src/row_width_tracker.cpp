/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/row_width_tracker.h"

#include <cmath>

#include "orchard_perception/config_check.h"

namespace orchard_perception
{
std::string RowWidthConfig::validate() const
{
  const bool expected_ok =
      std::isfinite(expected_row_width) &&
      (expected_row_width == 0.0 || (expected_row_width >= min_row_width && expected_row_width <= max_row_width));
  return ConfigCheck()
      .greater("min_row_width", min_row_width, 0.0)
      .require(std::isfinite(max_row_width) && max_row_width > min_row_width, "max_row_width", "> min_row_width")
      .require(expected_ok, "expected_row_width", "0 or within [min_row_width, max_row_width]")
      .greater("row_width_tolerance", row_width_tolerance, 0.0)
      .within("row_width_alpha", row_width_alpha, 0.0, true, 1.0, false)
      .atLeast("relearn_after", relearn_after, 1)
      .error();
}

RowWidthTracker::RowWidthTracker(const RowWidthConfig& config) : config_(validated(config, "RowWidthConfig"))
{
  reset();
}

void RowWidthTracker::reset()
{
  width_ = config_.expected_row_width;
  known_ = config_.expected_row_width > 0.0;
  measured_ = false;
  rejected_ = 0;
}

bool RowWidthTracker::pairWeight(double pair_width, double* weight) const
{
  if (!measured_)
  {
    *weight = 1.0;
    return true;
  }
  const double dw = (pair_width - width_) / config_.row_width_tolerance;
  if (std::fabs(dw) > 1.0)
    return false;
  *weight = std::exp(-0.5 * dw * dw);
  return true;
}

double RowWidthTracker::addPair(double pair_width)
{
  double confidence = 1.0;
  if (measured_)
  {
    const double dw = (pair_width - width_) / config_.row_width_tolerance;
    confidence = std::exp(-0.5 * dw * dw);
    width_ += config_.row_width_alpha * (pair_width - width_);
  }
  else
  {
    width_ = pair_width;
  }
  known_ = measured_ = true;
  rejected_ = 0;
  return confidence;
}

void RowWidthTracker::pairsRejected()
{
  // Pairs keep disagreeing with the learned width: the lane may have changed.
  if (measured_ && ++rejected_ >= config_.relearn_after)
  {
    measured_ = false;
    rejected_ = 0;
  }
}

void RowWidthTracker::forget()
{
  measured_ = false;
  rejected_ = 0;
}

}  // namespace orchard_perception
