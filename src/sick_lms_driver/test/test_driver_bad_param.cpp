/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * rostest: lms_driver_node given a bad parameter exits non-zero at start-up with
 * exactly one line of output, and that line names the parameter.
 */
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace
{
struct Run
{
  int exit_code = -1;
  std::vector<std::string> lines;
};

Run runNode(const std::string& args)
{
  // ROS_MASTER_URI comes from rostest; a unique name keeps runs apart.
  static int n = 0;
  const std::string cmd = std::string(LMS_DRIVER_NODE) + " __name:=bad_param_" + std::to_string(n++) + " " + args +
                          " 2>&1";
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
  int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

std::string joined(const Run& r)
{
  std::ostringstream s;
  for (const auto& l : r.lines)
    s << "  | " << l << "\n";
  return s.str();
}

void expectOneLineNaming(const std::string& args, const std::string& param)
{
  Run r = runNode(args);
  EXPECT_NE(r.exit_code, 0) << args;
  ASSERT_EQ(r.lines.size(), 1u) << args << "\n" << joined(r);
  EXPECT_NE(r.lines[0].find("~" + param), std::string::npos) << r.lines[0];
}

TEST(BadParameter, BaudNotAnLmsRate)
{
  expectOneLineNaming("_baud:=57600 _port:=/dev/null", "baud");
}

TEST(BadParameter, BaudOfWrongType)
{
  expectOneLineNaming("_baud:=fast", "baud");
}

TEST(BadParameter, Angle)
{
  expectOneLineNaming("_angle:=90", "angle");
}

TEST(BadParameter, Resolution)
{
  expectOneLineNaming("_resolution:=0.3", "resolution");
}

TEST(BadParameter, Units)
{
  expectOneLineNaming("_units:=inch", "units");
}

TEST(BadParameter, Address)
{
  expectOneLineNaming("_address:=300", "address");
}

TEST(BadParameter, TimeOffsetNotANumber)
{
  expectOneLineNaming("_time_offset:=soon", "time_offset");
  expectOneLineNaming("_time_offset:=-2.5", "time_offset");
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
