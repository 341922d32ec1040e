/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/consistency_gate.h"

#include <cmath>

#include "orchard_perception/config_check.h"
#include "orchard_perception/line_geometry.h"

namespace orchard_perception
{
std::string ConsistencyGateConfig::validate() const
{
  return ConfigCheck()
      .greater({ { "consistency_offset", consistency_offset }, { "consistency_angle", consistency_angle } }, 0.0)
      .atLeast({ { "consistency_offset_rate", consistency_offset_rate },
                 { "consistency_angle_rate", consistency_angle_rate } },
               0.0)
      .greater("consistency_max_age", consistency_max_age, 0.0)
      .within("consistency_min_confidence", consistency_min_confidence, 0.0, false, 1.0, false)
      .atLeast("consistency_reject_limit", consistency_reject_limit, 0)
      .error();
}

ConsistencyGate::ConsistencyGate(const ConsistencyGateConfig& config)
  : config_(validated(config, "ConsistencyGateConfig"))
{
}

void ConsistencyGate::reset()
{
  ref_valid_ = false;
  inconsistent_ = 0;
}

bool ConsistencyGate::open(double stamp)
{
  // The allowed change grows with the reference's age; an old or future
  // reference (clock jump) is not used.
  active_ = false;
  if (config_.consistency_reject_limit > 0 && ref_valid_ && std::isfinite(stamp))
  {
    const double dt = stamp - ref_stamp_;
    if (dt >= 0.0 && dt <= config_.consistency_max_age)
    {
      active_ = true;
      offset_ = config_.consistency_offset + config_.consistency_offset_rate * dt;
      angle_ = config_.consistency_angle + config_.consistency_angle_rate * dt;
    }
    else
    {
      ref_valid_ = false;
      inconsistent_ = 0;
    }
  }
  return active_;
}

bool ConsistencyGate::consistent(double lateral, double heading) const
{
  return std::fabs(lateral - ref_lateral_) <= offset_ && std::fabs(wrapLineAngle(heading - ref_heading_)) <= angle_;
}

bool ConsistencyGate::holdOutlier()
{
  if (++inconsistent_ < config_.consistency_reject_limit)
    return true;
  // Inconsistent for consistency_reject_limit scans in a row: a real change.
  inconsistent_ = 0;
  return false;
}

void ConsistencyGate::accept(double lateral, double heading, double confidence, double stamp)
{
  inconsistent_ = 0;
  if (!std::isfinite(stamp))
  {
    ref_valid_ = false;
    return;
  }
  // A weak estimate (a lone row with few votes, a pair off the learned width)
  // is reported but does not become the reference: it would let the next
  // outlier through.
  if (confidence < config_.consistency_min_confidence)
    return;
  ref_valid_ = true;
  ref_lateral_ = lateral;
  ref_heading_ = heading;
  ref_stamp_ = stamp;
}

}  // namespace orchard_perception
