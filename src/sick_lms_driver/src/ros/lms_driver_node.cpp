/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <algorithm>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

#include "sick_lms_driver/bad_parameter.h"

// Node entry point: loads sick_lms_driver/LmsDriverNodelet into this process.
int main(int argc, char** argv)
{
  ros::init(argc, argv, "lms_driver_node");
  // The loader's start-up chatter would bury the one line a bad parameter produces.
  if (ros::console::set_logger_level(ROSCONSOLE_ROOT_LOGGER_NAME ".nodelet", ros::console::levels::Warn))
    ros::console::notifyLoggerLevelsChanged();
  nodelet::Loader loader;
  nodelet::M_string remap(ros::names::getRemappings());
  nodelet::V_string nargv;
  const std::string name = ros::this_node::getName();
  bool loaded = false;
  try
  {
    loaded = loader.load(name, "sick_lms_driver/LmsDriverNodelet", remap, nargv);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s: cannot load sick_lms_driver/LmsDriverNodelet: %s", name.c_str(), e.what());
    return 1;
  }
  const auto names = loader.listLoadedNodelets();
  if (!loaded || std::find(names.begin(), names.end(), name) == names.end())
  {
    // The nodelet already logged the one-line reason of a bad parameter.
    return sick_lms_driver::badParameterNoted() ? sick_lms_driver::kExitBadParameter : 1;
  }
  ros::spin();
  return 0;
}
