/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file emulator_ros.h
/// \brief ROS wrapper of the LMS 2xx emulator (sim/scan in, ~unplug).
#ifndef SICK_LMS_DRIVER_EMULATOR_ROS_H
#define SICK_LMS_DRIVER_EMULATOR_ROS_H

#include "sick_lms_driver/emulator.h"

namespace sick_lms_driver
{

/// \brief Run the emulator as a ROS node until shutdown.
/// \param argc,argv  command line (ROS remappings are consumed by ros::init)
/// \param options    settings from the command line; private params override them
/// \return process exit code
int runRosEmulator(int argc, char** argv, EmulatorOptions options);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_ROS_H
