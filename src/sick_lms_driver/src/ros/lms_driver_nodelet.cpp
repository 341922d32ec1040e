/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <memory>
#include <string>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "sick_lms_driver/lms_driver_ros.h"

namespace sick_lms_driver
{
/// Nodelet entry point: builds LmsDriverRos, nothing else.
class LmsDriverNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      driver_.reset(new LmsDriverRos(getNodeHandle(), getPrivateNodeHandle()));
    }
    catch (const BadParameter& e)
    {
      // One line, "<node name>: parameter ~<name>: <problem>".
      const std::string& name = getName();
      ROS_FATAL("%s: %s", name.c_str() + (name.rfind('/', 0) == 0 ? 1 : 0), e.what());
      noteBadParameter();
      // Fail the load: a node that loaded this nodelet exits with status 2.
      throw;
    }
  }

  std::unique_ptr<LmsDriverRos> driver_;
};

}  // namespace sick_lms_driver

PLUGINLIB_EXPORT_CLASS(sick_lms_driver::LmsDriverNodelet, nodelet::Nodelet)
