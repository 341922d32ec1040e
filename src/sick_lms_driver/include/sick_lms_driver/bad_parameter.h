/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef SICK_LMS_DRIVER_BAD_PARAMETER_H
#define SICK_LMS_DRIVER_BAD_PARAMETER_H

#include <stdexcept>
#include <string>

namespace sick_lms_driver
{
/// Exit status of a process stopped by a bad parameter.
constexpr int kExitBadParameter = 2;

/// A parameter that cannot be used; what() is "parameter ~name: problem".
class BadParameter : public std::invalid_argument
{
public:
  /// @param name the parameter's name without "~"; @param problem what is wrong with its value
  BadParameter(const std::string& name, const std::string& problem)
    : std::invalid_argument("parameter ~" + name + ": " + problem)
  {
  }
};

/**
 * Records in this process that a driver refused its parameters. The nodelet loader
 * reports a failed onInit only as "not loaded"; the node that loaded it reads this
 * to exit with kExitBadParameter.
 */
void noteBadParameter();

/// True once noteBadParameter() was called in this process.
bool badParameterNoted();

}  // namespace sick_lms_driver

#endif  // SICK_LMS_DRIVER_BAD_PARAMETER_H
