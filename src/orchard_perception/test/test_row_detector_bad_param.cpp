/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// rostest: row_detector_node given a bad parameter exits with status 2 at
// start-up, and prints exactly one line: a FATAL
// "<node>: parameter ~<name>: <problem>".
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.h"

namespace
{
// Runs the node under a fresh name (earlier runs' private parameters stay
// out of the next one); ROS_MASTER_URI comes from rostest.
void expectOneLineNaming(const std::string& args, const std::string& param)
{
  static int n = 0;
  const std::string name = "bad_param_" + std::to_string(n++);
  const orchard_perception::test::CommandResult r =
      orchard_perception::test::runCommand(std::string(ROW_DETECTOR_NODE) + " __name:=" + name + " " + args);
  std::ostringstream all;
  for (const std::string& l : r.lines)
    all << "  | " << l << "\n";
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << all.str();
  ASSERT_EQ(r.lines.size(), 1u) << args << "\n" << all.str();
  // rosconsole may colour the line.
  const std::string line = std::regex_replace(r.lines[0], std::regex("\x1b\\[[0-9;]*m"), "");
  const std::regex want("\\[FATAL\\] \\[[0-9.]+\\]: " + name + ": parameter ~" + param + ": \\S.*");
  EXPECT_TRUE(std::regex_match(line, want)) << line;
}

TEST(BadParameter, MethodUnknown) { expectOneLineNaming("_method:=hough3d", "method"); }

TEST(BadParameter, CellSizeOfWrongType) { expectOneLineNaming("_cell_size:=fine", "cell_size"); }

TEST(BadParameter, RowWidthsInverted)
{
  expectOneLineNaming("_min_row_width:=4.0 _max_row_width:=3.0", "max_row_width");
}

TEST(BadParameter, ObstacleMinWidthNegative) { expectOneLineNaming("_obstacle_min_width:=-0.1", "obstacle_min_width"); }

TEST(BadParameter, UnknownMinDepthNegative) { expectOneLineNaming("_unknown_min_depth:=-0.5", "unknown_min_depth"); }

TEST(BadParameter, UnknownMinDepthOfWrongType) { expectOneLineNaming("_unknown_min_depth:=deep", "unknown_min_depth"); }

TEST(BadParameter, ConsistencyOffsetZero) { expectOneLineNaming("_consistency_offset:=0.0", "consistency_offset"); }

TEST(BadParameter, ConsistencyRejectLimitNegative)
{
  expectOneLineNaming("_consistency_reject_limit:=-2", "consistency_reject_limit");
}

TEST(BadParameter, HoughThresholdOfWrongType) { expectOneLineNaming("_hough_threshold:=many", "hough_threshold"); }

TEST(BadParameter, RefineMinGateAboveInitialGate)
{
  expectOneLineNaming("_refine_initial_gate:=0.2 _refine_min_gate:=0.25", "refine_min_gate");
}

TEST(BadParameter, ReferenceFrameEmpty) { expectOneLineNaming("_reference_frame:=''", "reference_frame"); }

TEST(BadParameter, VehicleWithoutItsFront)
{
  expectOneLineNaming("_vehicle/tractor/footprint/half_width:=0.8", "vehicle/tractor/footprint/front");
}

TEST(BadParameter, VehicleSteeringAngleZero)
{
  expectOneLineNaming(
      "_vehicle/tractor/footprint/front:=3.2 _vehicle/tractor/footprint/half_width:=0.8 "
      "_vehicle/tractor/wheelbase:=2.1 _vehicle/tractor/max_steering_angle_deg:=0.0",
      "vehicle/tractor/max_steering_angle_deg");
}

TEST(BadParameter, MaxRateBelowMinRate) { expectOneLineNaming("_min_rate:=20.0 _max_rate:=10.0", "max_rate"); }

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
