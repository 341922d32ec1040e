/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Counts the heap allocations of a test binary (test_util.h: allocationCount(),
// threadAllocationCount()) by replacing the global operator new, so a hot path
// can be checked to make none.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "test_util.h"

namespace
{
std::atomic<std::uint64_t> g_allocations{ 0 };
// Per thread as well: a test reads the driver thread's count from its own callback.
thread_local std::uint64_t t_allocations = 0;
}  // namespace

void* operator new(std::size_t n)
{
  ++g_allocations;
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

std::uint64_t sick_lms_driver::test::allocationCount() { return g_allocations.load(); }

std::uint64_t sick_lms_driver::test::threadAllocationCount() { return t_allocations; }
