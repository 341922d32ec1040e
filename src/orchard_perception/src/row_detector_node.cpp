/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Standalone row detector: loads orchard_perception/RowDetectorNodelet into this process
// (exit status 2 on a bad parameter, 1 when the nodelet cannot be loaded).
#include <ros/ros.h>

#include <nodelet/loader.h>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "row_detector");
  // The loader's start-up chatter would make a bad parameter's one fatal line two.
  if (ros::console::set_logger_level(ROSCONSOLE_ROOT_LOGGER_NAME ".nodelet", ros::console::levels::Warn))
    ros::console::notifyLoggerLevelsChanged();
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  // A bad parameter ends this process with status 2 (the nodelet logs why).
  const nodelet::V_string my_argv = { "--exit-on-bad-parameter" };
  if (!loader.load(ros::this_node::getName(), "orchard_perception/RowDetectorNodelet", remappings, my_argv))
    return 1;
  ros::spin();
  return 0;
}
