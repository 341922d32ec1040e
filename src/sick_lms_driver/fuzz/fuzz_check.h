/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// The fuzz targets' invariant check: a broken invariant is named (file and
// line) and aborts, so that libFuzzer keeps the input that broke it.
#ifndef SICK_LMS_DRIVER_FUZZ_CHECK_H
#define SICK_LMS_DRIVER_FUZZ_CHECK_H

#include <cstdio>
#include <cstdlib>

/// @brief Names the broken invariant on stderr and aborts.
[[noreturn]] inline void fuzzFail(const char* file, int line)
{
  std::fprintf(stderr, "invariant broken at %s:%d\n", file, line);
  std::abort();
}

#define check(ok) ((ok) ? (void)0 : fuzzFail(__FILE__, __LINE__))

#endif  // SICK_LMS_DRIVER_FUZZ_CHECK_H
