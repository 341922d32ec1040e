/*
 * Copyright (c) 2026, orchard_nav maintainers. BSD-3-Clause.
 */
#include <memory>
#include <stdexcept>

#include <ros/ros.h>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "orchard_perception/row_detector_ros.h"

namespace orchard_perception
{
/**
 * @brief Nodelet entry point of the row detector; all logic is in RowDetectorRos.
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
    catch (const std::invalid_argument& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }

  std::unique_ptr<RowDetectorRos> impl_;
};

}  // namespace orchard_perception

PLUGINLIB_EXPORT_CLASS(orchard_perception::RowDetectorNodelet, nodelet::Nodelet)
