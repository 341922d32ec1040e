/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
/// \file emulator_ros.h
/// \brief ROS wrapper of the LMS 2xx emulator (sim/scan in, ~unplug).
#ifndef SICK_LMS_DRIVER_EMULATOR_ROS_H
#define SICK_LMS_DRIVER_EMULATOR_ROS_H

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "sick_lms_driver/emulator.h"

namespace sick_lms_driver
{

/// \brief Read the node's private parameters over the values in force (the command
/// line's, EmulatorOptions' defaults without one; config/lms2xx_emulator.yaml states
/// these defaults, test_defaults checks it): ~link (required), ~baud, ~type,
/// ~corrupt_every, ~garbage_every, ~drop_bytes, ~status_flags, ~refuse_baud, ~wall_clock.
/// \param pnh         node handle of the parameters (the node's private one)
/// \param options     in: the values in force; out: with the parameters set
/// \param wall_clock  in/out: ~wall_clock (stay on the steady clock on sim time)
/// \param names_read  if not null: receives every parameter name read
/// \return empty, or the one-line problem of the first bad parameter ("parameter ~name: ...")
std::string readEmulatorParams(ros::NodeHandle& pnh, EmulatorOptions* options, bool* wall_clock,
                               std::vector<std::string>* names_read = nullptr);

/// \brief Run the emulator as a ROS node until shutdown.
/// \param argc,argv  command line (ROS remappings are consumed by ros::init)
/// \param options    settings from the command line; private params override them
/// \return process exit code
int runRosEmulator(int argc, char** argv, EmulatorOptions options);

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_EMULATOR_ROS_H
