/*
 * Copyright (c) 2026, orchard_nav maintainers. BSD-3-Clause.
 */
// rostest: row_detector_node given a bad parameter exits non-zero at start-up
// with exactly one line of output, and that line names the parameter.
#include <sys/wait.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace
{
struct Run
{
  int exit_code = -1;
  std::vector<std::string> lines;
};

Run runNode(const std::string& args)
{
  // ROS_MASTER_URI comes from rostest; a fresh name per run keeps earlier
  // runs' private parameters out of the next one.
  static int n = 0;
  const std::string name = "bad_param_" + std::to_string(n++);
  const std::string cmd = std::string(ROW_DETECTOR_NODE) + " __name:=" + name + " " + args + " 2>&1";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr)
    return r;
  char buf[1024];
  while (fgets(buf, sizeof(buf), p) != nullptr)
  {
    std::string line(buf);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
      line.pop_back();
    if (!line.empty())
      r.lines.push_back(line);
  }
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

void expectOneLineNaming(const std::string& args, const std::string& param)
{
  const Run r = runNode(args);
  std::ostringstream all;
  for (const std::string& l : r.lines)
    all << "  | " << l << "\n";
  EXPECT_NE(r.exit_code, 0) << args;
  ASSERT_EQ(r.lines.size(), 1u) << args << "\n" << all.str();
  EXPECT_NE(r.lines[0].find("/" + param + ":"), std::string::npos) << r.lines[0];
}

TEST(BadParameter, MethodUnknown)
{
  expectOneLineNaming("_method:=hough3d", "method");
}

TEST(BadParameter, CellSizeOfWrongType)
{
  expectOneLineNaming("_cell_size:=fine", "cell_size");
}

TEST(BadParameter, RowWidthsInverted)
{
  expectOneLineNaming("_min_row_width:=4.0 _max_row_width:=3.0", "max_row_width");
}

TEST(BadParameter, ObstacleMinWidthNegative)
{
  expectOneLineNaming("_obstacle_min_width:=-0.1", "obstacle_min_width");
}

TEST(BadParameter, UnknownMinDepthNegative)
{
  expectOneLineNaming("_unknown_min_depth:=-0.5", "unknown_min_depth");
}

TEST(BadParameter, UnknownMinDepthOfWrongType)
{
  expectOneLineNaming("_unknown_min_depth:=deep", "unknown_min_depth");
}

TEST(BadParameter, ConsistencyOffsetZero)
{
  expectOneLineNaming("_consistency_offset:=0.0", "consistency_offset");
}

TEST(BadParameter, ConsistencyRejectLimitNegative)
{
  expectOneLineNaming("_consistency_reject_limit:=-2", "consistency_reject_limit");
}

TEST(BadParameter, ReferenceFrameEmpty)
{
  expectOneLineNaming("_reference_frame:=''", "reference_frame");
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
