/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// RowWidthTracker on its own: the prior, learning from pairs, judging pairs,
// relearning after rejected scans, the centreline from one row.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "orchard_perception/row_width_tracker.h"

using orchard_perception::RowWidthConfig;
using orchard_perception::RowWidthTracker;

TEST(RowWidthTracker, PriorIsKnownButJudgesNoPair)
{
  RowWidthTracker t;
  EXPECT_TRUE(t.known());
  EXPECT_FALSE(t.measured());
  EXPECT_EQ(t.width(), 3.0);
  double weight = 0.0;
  // Only a measured width turns pairs down: the prior takes any plausible pair.
  EXPECT_TRUE(t.pairWeight(6.0, &weight));
  EXPECT_EQ(weight, 1.0);
  RowWidthConfig c;
  c.expected_row_width = 0.0;
  RowWidthTracker unknown(c);
  EXPECT_FALSE(unknown.known());
  EXPECT_FALSE(unknown.measured());
}

TEST(RowWidthTracker, FirstPairIsTakenAsItIsThenAveraged)
{
  RowWidthTracker t;
  EXPECT_EQ(t.addPair(4.0), 1.0);
  EXPECT_TRUE(t.known() && t.measured());
  EXPECT_EQ(t.width(), 4.0);
  // dw = 0.2 / 0.5 tolerances; the average moves alpha = 0.1 of the way.
  EXPECT_DOUBLE_EQ(t.addPair(4.2), std::exp(-0.5 * 0.4 * 0.4));
  EXPECT_DOUBLE_EQ(t.width(), 4.02);
}

TEST(RowWidthTracker, PairsOffTheMeasuredWidthAreRejected)
{
  RowWidthTracker t;
  t.addPair(3.0);
  double weight = -1.0;
  EXPECT_TRUE(t.pairWeight(3.25, &weight));
  EXPECT_DOUBLE_EQ(weight, std::exp(-0.5 * 0.5 * 0.5));
  EXPECT_TRUE(t.pairWeight(3.5, &weight));  // exactly one tolerance off
  EXPECT_DOUBLE_EQ(weight, std::exp(-0.5));
  EXPECT_FALSE(t.pairWeight(3.51, &weight));
  EXPECT_FALSE(t.pairWeight(2.4, &weight));
}

TEST(RowWidthTracker, RelearnsAfterRelearnAfterRejectedScansInARow)
{
  RowWidthConfig c;
  c.relearn_after = 4;
  RowWidthTracker t(c);
  t.addPair(3.0);
  for (int i = 0; i < 3; ++i)
    t.pairsRejected();
  EXPECT_TRUE(t.measured());
  // A pair taken in between starts the count again.
  t.addPair(3.0);
  for (int i = 0; i < 3; ++i)
    t.pairsRejected();
  EXPECT_TRUE(t.measured());
  t.pairsRejected();
  EXPECT_FALSE(t.measured());
  // Still known for a lone row; the next pair is taken as it is.
  EXPECT_TRUE(t.known());
  EXPECT_EQ(t.width(), 3.0);
  double weight = 0.0;
  EXPECT_TRUE(t.pairWeight(4.2, &weight));
  EXPECT_EQ(t.addPair(4.2), 1.0);
  EXPECT_EQ(t.width(), 4.2);
}

TEST(RowWidthTracker, ForgetDropsTheMeasuredWidthAtOnce)
{
  RowWidthTracker t;
  t.forget();  // nothing measured: still the prior
  EXPECT_TRUE(t.known());
  EXPECT_FALSE(t.measured());
  EXPECT_EQ(t.width(), 3.0);
  t.addPair(5.8);
  double weight = 0.0;
  EXPECT_FALSE(t.pairWeight(2.9, &weight));
  t.forget();
  EXPECT_FALSE(t.measured());
  // known for a lone row until a pair is seen; that pair is taken as it is
  EXPECT_TRUE(t.known());
  EXPECT_EQ(t.width(), 5.8);
  EXPECT_TRUE(t.pairWeight(2.9, &weight));
  EXPECT_EQ(t.addPair(2.9), 1.0);
  EXPECT_EQ(t.width(), 2.9);
  EXPECT_TRUE(t.measured());
}

TEST(RowWidthTracker, RejectedScansCountOnlyWhileMeasured)
{
  RowWidthConfig c;
  c.relearn_after = 2;
  RowWidthTracker t(c);
  for (int i = 0; i < 5; ++i)
    t.pairsRejected();
  EXPECT_FALSE(t.measured());
  t.addPair(3.0);
  t.pairsRejected();
  EXPECT_TRUE(t.measured());
}

TEST(RowWidthTracker, CentrelineFromOneRow)
{
  RowWidthTracker t;
  t.addPair(3.0);
  EXPECT_DOUBLE_EQ(t.centreOffset(1.7), 0.2);   // left row 1.7 m left: centre 0.2 m left
  EXPECT_DOUBLE_EQ(t.centreOffset(-1.2), 0.3);  // right row 1.2 m right: centre 0.3 m left
}

TEST(RowWidthTracker, ResetGoesBackToThePrior)
{
  RowWidthTracker t;
  t.addPair(4.0);
  t.reset();
  EXPECT_TRUE(t.known());
  EXPECT_FALSE(t.measured());
  EXPECT_EQ(t.width(), 3.0);
}

TEST(RowWidthTracker, RejectsBadConfig)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RowWidthConfig c;
  c.min_row_width = 0.0;
  EXPECT_THROW(RowWidthTracker t(c), std::invalid_argument);
  c = RowWidthConfig();
  c.max_row_width = c.min_row_width;
  EXPECT_EQ(c.validate(), "max_row_width must be > min_row_width");
  c = RowWidthConfig();
  c.expected_row_width = 9.0;
  EXPECT_EQ(c.validate(), "expected_row_width must be 0 or within [min_row_width, max_row_width]");
  c.expected_row_width = nan;
  EXPECT_THROW(RowWidthTracker t(c), std::invalid_argument);
  c = RowWidthConfig();
  c.row_width_tolerance = 0.0;
  EXPECT_EQ(c.validate(), "row_width_tolerance must be > 0");
  c = RowWidthConfig();
  c.row_width_alpha = 1.5;
  EXPECT_EQ(c.validate(), "row_width_alpha must be in (0, 1]");
  c.row_width_alpha = 1.0;
  EXPECT_EQ(c.validate(), "");
  c.relearn_after = 0;
  EXPECT_EQ(c.validate(), "relearn_after must be >= 1");
}
