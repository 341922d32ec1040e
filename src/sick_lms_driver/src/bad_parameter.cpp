/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/bad_parameter.h"

#include <atomic>

namespace sick_lms_driver
{
namespace
{
std::atomic<bool> g_bad_parameter{ false };
}  // namespace

void noteBadParameter() { g_bad_parameter = true; }

bool badParameterNoted() { return g_bad_parameter.load(); }

}  // namespace sick_lms_driver
