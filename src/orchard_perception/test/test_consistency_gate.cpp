/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// ConsistencyGate on its own: when it is active, the allowance growing with
// the reference's age, weak estimates, held outliers and accepted changes.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "orchard_perception/consistency_gate.h"

using orchard_perception::ConsistencyGate;
using orchard_perception::ConsistencyGateConfig;

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST(ConsistencyGate, InactiveWithoutAReferenceOrAStamp)
{
  ConsistencyGate g;
  EXPECT_FALSE(g.open(10.0));
  g.accept(0.1, 0.02, 1.0, 10.0);
  EXPECT_FALSE(g.open(kNaN));
  EXPECT_TRUE(g.open(10.01));
  // An estimate without a stamp drops the reference.
  g.accept(0.1, 0.02, 1.0, kNaN);
  EXPECT_FALSE(g.open(10.02));
  // consistency_reject_limit 0: off.
  ConsistencyGateConfig c;
  c.consistency_reject_limit = 0;
  ConsistencyGate off(c);
  off.accept(0.1, 0.02, 1.0, 10.0);
  EXPECT_FALSE(off.open(10.01));
}

TEST(ConsistencyGate, AllowanceGrowsWithTheReferencesAge)
{
  ConsistencyGate g;
  g.accept(0.1, 0.02, 1.0, 10.0);
  ASSERT_TRUE(g.open(10.2));
  // 0.25 m + 0.5 m/s * 0.2 s; 0.07 rad + 0.5 rad/s * 0.2 s.
  EXPECT_NEAR(g.allowedOffset(), 0.35, 1e-12);
  EXPECT_NEAR(g.allowedAngle(), 0.17, 1e-12);
  EXPECT_TRUE(g.consistent(0.1 + 0.34, 0.02));
  EXPECT_FALSE(g.consistent(0.1 + 0.36, 0.02));
  EXPECT_TRUE(g.consistent(0.1 - 0.34, 0.02 - 0.16));
  EXPECT_FALSE(g.consistent(0.1, 0.02 + 0.18));
  ASSERT_TRUE(g.open(10.0));
  EXPECT_NEAR(g.allowedOffset(), 0.25, 1e-12);
  EXPECT_FALSE(g.consistent(0.1 + 0.26, 0.02));
}

TEST(ConsistencyGate, LineDirectionsWrapAtHalfAPi)
{
  ConsistencyGate g;
  g.accept(0.0, M_PI_2 - 0.01, 1.0, 1.0);
  ASSERT_TRUE(g.open(1.0));
  // The same line direction, the other side of the wrap.
  EXPECT_TRUE(g.consistent(0.0, -M_PI_2 + 0.01));
}

TEST(ConsistencyGate, OldOrFutureReferenceIsForgotten)
{
  ConsistencyGate g;
  g.accept(0.1, 0.0, 1.0, 10.0);
  EXPECT_FALSE(g.open(10.51));  // older than consistency_max_age
  EXPECT_FALSE(g.open(10.1));   // forgotten, not only skipped
  g.accept(0.1, 0.0, 1.0, 10.0);
  EXPECT_FALSE(g.open(9.9));  // a clock jump backwards
  EXPECT_FALSE(g.open(10.1));
}

TEST(ConsistencyGate, WeakEstimateDoesNotBecomeTheReference)
{
  ConsistencyGate g;
  g.accept(0.1, 0.0, 1.0, 10.0);
  g.accept(0.6, 0.1, 0.2, 10.01);  // below consistency_min_confidence 0.25
  ASSERT_TRUE(g.open(10.02));
  EXPECT_TRUE(g.consistent(0.1, 0.0));
  EXPECT_FALSE(g.consistent(0.6, 0.1));
  ConsistencyGate fresh;
  fresh.accept(0.6, 0.1, 0.2, 10.0);
  EXPECT_FALSE(fresh.open(10.01));
}

TEST(ConsistencyGate, HoldsOutliersUntilTheRejectLimit)
{
  ConsistencyGate g;  // consistency_reject_limit 3
  EXPECT_TRUE(g.holdOutlier());
  EXPECT_TRUE(g.holdOutlier());
  EXPECT_FALSE(g.holdOutlier());  // the third in a row: a real change
  EXPECT_TRUE(g.holdOutlier());   // the count starts again
  // An accepted estimate ends the run.
  g.accept(0.0, 0.0, 1.0, 1.0);
  EXPECT_TRUE(g.holdOutlier());
  EXPECT_TRUE(g.holdOutlier());
  EXPECT_FALSE(g.holdOutlier());
  ConsistencyGateConfig c;
  c.consistency_reject_limit = 1;
  ConsistencyGate at_once(c);
  EXPECT_FALSE(at_once.holdOutlier());
}

TEST(ConsistencyGate, PassAndResetLetTheScanThrough)
{
  ConsistencyGate g;
  g.accept(0.0, 0.0, 1.0, 1.0);
  ASSERT_TRUE(g.open(1.01));
  g.pass();
  EXPECT_FALSE(g.active());
  EXPECT_TRUE(g.open(1.02));  // the reference is kept for the next scan
  g.reset();
  EXPECT_FALSE(g.open(1.03));
}

TEST(ConsistencyGate, RejectsBadConfig)
{
  ConsistencyGateConfig c;
  c.consistency_offset = 0.0;
  EXPECT_THROW(ConsistencyGate g(c), std::invalid_argument);
  c = ConsistencyGateConfig();
  c.consistency_angle = kNaN;
  EXPECT_EQ(c.validate(), "consistency_angle must be > 0");
  c = ConsistencyGateConfig();
  c.consistency_offset_rate = -0.1;
  EXPECT_EQ(c.validate(), "consistency_offset_rate must be >= 0");
  c = ConsistencyGateConfig();
  c.consistency_max_age = 0.0;
  EXPECT_EQ(c.validate(), "consistency_max_age must be > 0");
  c = ConsistencyGateConfig();
  c.consistency_min_confidence = 1.1;
  EXPECT_EQ(c.validate(), "consistency_min_confidence must be in [0, 1]");
  c = ConsistencyGateConfig();
  c.consistency_reject_limit = -1;
  EXPECT_EQ(c.validate(), "consistency_reject_limit must be >= 0");
}
