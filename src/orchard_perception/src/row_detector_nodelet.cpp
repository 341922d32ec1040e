/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <ros/ros.h>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "orchard_perception/row_detector_ros.h"

namespace orchard_perception
{
/**
 * @brief Nodelet entry point of the row detector; all logic is in RowDetectorRos.
 *
 * A bad parameter is one FATAL line "<name>: parameter ~<param>: <problem>"
 * and a failed load; loaded by row_detector_node (which passes
 * --exit-on-bad-parameter) the process then exits with status 2.
 */
class RowDetectorNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      // Single-threaded handles: the scan callback and the diagnostics timer never overlap.
      impl_ = std::make_unique<RowDetectorRos>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const BadParameter& e)
    {
      const std::string& name = getName();
      NODELET_FATAL("%s: %s", name.c_str() + (name.rfind('/', 0) == 0 ? 1 : 0), e.what());
      for (const std::string& a : getMyArgv())
        if (a == "--exit-on-bad-parameter")
        {
          std::fflush(nullptr);
          std::_Exit(2);
        }
      throw;
    }
  }

  std::unique_ptr<RowDetectorRos> impl_;
};

}  // namespace orchard_perception

PLUGINLIB_EXPORT_CLASS(orchard_perception::RowDetectorNodelet, nodelet::Nodelet)
