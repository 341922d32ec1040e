/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * rostest: the package defaults files state the nodes' own defaults. Each file is
 * loaded (by defaults.test) into a namespace of its own and read there by the node's
 * parameter reader: every key of the file is a parameter the node reads, every
 * parameter it reads is in the file (but the emulator's required ~link), and the
 * values read equal the defaults of the code. The READMEs' tables are checked
 * against the same files (tests/pytest/test_readme_defaults.py).
 */
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "emulator_ros.h"
#include "sick_lms_driver/lms_driver_ros.h"

using namespace sick_lms_driver;

namespace
{
/// The parameter names directly under the namespace ns ("/a": "/a/x" -> "x").
std::set<std::string> keysUnder(const std::string& ns)
{
  std::vector<std::string> all;
  ros::NodeHandle().getParamNames(all);
  std::set<std::string> keys;
  const std::string prefix = ns + "/";
  for (const std::string& name : all)
    if (name.compare(0, prefix.size(), prefix) == 0)
      keys.insert(name.substr(prefix.size()));
  return keys;
}

std::string joined(const std::set<std::string>& names)
{
  std::ostringstream s;
  for (const std::string& n : names)
    s << n << " ";
  return s.str();
}

/// The driver parameters that differ between a and b.
std::set<std::string> differences(const LmsDriverParams& a, const LmsDriverParams& b)
{
  std::set<std::string> d;
  auto check = [&d](bool same, const char* name)
  {
    if (!same)
      d.insert(name);
  };
  check(a.config.port == b.config.port, "serial_port");
  check(a.config.baud == b.config.baud, "serial_baud");
  check(a.frame_id == b.frame_id, "frame_id");
  check(a.time_offset == b.time_offset, "time_offset");
  check(a.line_clock == b.line_clock, "line_clock");
  check(a.config.angle == b.config.angle, "angle");
  check(a.config.resolution == b.config.resolution, "resolution");
  check(a.config.units == b.config.units, "units");
  check(a.config.address == b.config.address, "address");
  check(a.diagnostic_tolerance == b.diagnostic_tolerance, "diagnostic_tolerance");
  check(a.config.baud_attempts == b.config.baud_attempts, "baud_attempts");
  return d;
}

/// The emulator parameters that differ between (a, wall_a) and (b, wall_b).
std::set<std::string> differences(const EmulatorOptions& a, bool wall_a, const EmulatorOptions& b, bool wall_b)
{
  std::set<std::string> d;
  auto check = [&d](bool same, const char* name)
  {
    if (!same)
      d.insert(name);
  };
  check(a.baud == b.baud, "baud");
  check(a.type == b.type, "type");
  check(a.corrupt_every == b.corrupt_every, "corrupt_every");
  check(a.garbage_every == b.garbage_every, "garbage_every");
  check(a.drop_bytes == b.drop_bytes, "drop_bytes");
  check(a.status_flags == b.status_flags, "status_flags");
  check(a.refuse_baud == b.refuse_baud, "refuse_baud");
  check(wall_a == wall_b, "wall_clock");
  return d;
}

/// A copy of the file's namespace `from` in `to`, with one parameter changed.
void copyWith(const std::string& from, const std::string& to, const std::string& name, const XmlRpc::XmlRpcValue& v)
{
  ros::NodeHandle nh;
  for (const std::string& key : keysUnder(from))
  {
    XmlRpc::XmlRpcValue value;
    ASSERT_TRUE(nh.getParam(from + "/" + key, value)) << key;
    nh.setParam(to + "/" + key, value);
  }
  nh.setParam(to + "/" + name, v);
}
}  // namespace

TEST(Defaults, DriverFileStatesTheDriverDefaults)
{
  const std::set<std::string> keys = keysUnder("/lms_driver_file");
  ASSERT_FALSE(keys.empty()) << "config/lms_driver.yaml not loaded";
  ros::NodeHandle file("/lms_driver_file");
  std::vector<std::string> read;
  const LmsDriverParams loaded = readLmsDriverParams(file, &read);
  const std::set<std::string> read_set(read.begin(), read.end());
  EXPECT_EQ(read_set, keys) << "read: " << joined(read_set) << "\nin the file: " << joined(keys);
  EXPECT_EQ(differences(loaded, LmsDriverParams()), std::set<std::string>()) << "file values that are not the code's";
}

TEST(Defaults, DriverComparisonSeesAChangedValue)
{
  copyWith("/lms_driver_file", "/lms_driver_changed", "angle", XmlRpc::XmlRpcValue(100));
  ros::NodeHandle changed("/lms_driver_changed");
  EXPECT_EQ(differences(readLmsDriverParams(changed), LmsDriverParams()), std::set<std::string>({ "angle" }));
}

TEST(Defaults, EmulatorFileStatesTheEmulatorDefaults)
{
  const std::set<std::string> keys = keysUnder("/lms2xx_emulator_file");
  ASSERT_FALSE(keys.empty()) << "config/lms2xx_emulator.yaml not loaded";
  ros::NodeHandle file("/lms2xx_emulator_file");
  EmulatorOptions loaded;
  loaded.link = "/tmp/unused";  // required: no default, not in the file
  bool wall_clock = false;
  std::vector<std::string> read;
  EXPECT_EQ(readEmulatorParams(file, &loaded, &wall_clock, &read), "");
  std::set<std::string> read_set(read.begin(), read.end());
  EXPECT_EQ(read_set.erase("link"), 1u);
  EXPECT_EQ(read_set, keys) << "read: " << joined(read_set) << "\nin the file: " << joined(keys);
  EXPECT_EQ(differences(loaded, wall_clock, EmulatorOptions(), false), std::set<std::string>())
      << "file values that are not the code's";
}

TEST(Defaults, EmulatorComparisonSeesAChangedValue)
{
  copyWith("/lms2xx_emulator_file", "/lms2xx_emulator_changed", "type", XmlRpc::XmlRpcValue("LMS291;S05;V02.10"));
  ros::NodeHandle changed("/lms2xx_emulator_changed");
  EmulatorOptions loaded;
  loaded.link = "/tmp/unused";
  bool wall_clock = false;
  EXPECT_EQ(readEmulatorParams(changed, &loaded, &wall_clock), "");
  EXPECT_EQ(differences(loaded, wall_clock, EmulatorOptions(), false), std::set<std::string>({ "type" }));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_defaults");
  return RUN_ALL_TESTS();
}
