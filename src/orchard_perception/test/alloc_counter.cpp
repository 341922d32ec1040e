/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// Counts the heap allocations of a test binary (test_util.h:
// allocationCount()) by interposing glibc's malloc family: operator new and
// OpenCV's cv::fastMalloc (posix_memalign) both end up here, so nothing that
// allocates is missed. The allocations themselves are glibc's own.
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>

#include "test_util.h"

namespace
{
std::atomic<std::uint64_t> g_allocations{ 0 };
}

extern "C"
{
  void* __libc_malloc(std::size_t n);
  void* __libc_calloc(std::size_t count, std::size_t n);
  void* __libc_realloc(void* p, std::size_t n);
  void* __libc_memalign(std::size_t alignment, std::size_t n);

  void* malloc(std::size_t n)
  {
    ++g_allocations;
    return __libc_malloc(n);
  }

  void* calloc(std::size_t count, std::size_t n)
  {
    ++g_allocations;
    return __libc_calloc(count, n);
  }

  void* realloc(void* p, std::size_t n)
  {
    ++g_allocations;
    return __libc_realloc(p, n);
  }

  void* memalign(std::size_t alignment, std::size_t n)
  {
    ++g_allocations;
    return __libc_memalign(alignment, n);
  }

  void* aligned_alloc(std::size_t alignment, std::size_t n)
  {
    ++g_allocations;
    return __libc_memalign(alignment, n);
  }

  int posix_memalign(void** out, std::size_t alignment, std::size_t n)
  {
    ++g_allocations;
    void* p = __libc_memalign(alignment, n);
    if (p == nullptr)
      return ENOMEM;
    *out = p;
    return 0;
  }
}

std::uint64_t orchard_perception::test::allocationCount() { return g_allocations; }
