/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_TEST_UTIL_H
#define ORCHARD_PERCEPTION_TEST_UTIL_H

// Helpers shared by this package's C++ tests (scan builders are in
// synthetic_orchard.h): waiting for a condition with a deadline, running a
// command and capturing its output, counting heap allocations.

#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace orchard_perception
{
namespace test
{
/**
 * @brief Polls done() every 20 ms until it returns true or timeout passes
 * (steady clock: a deadline, not a measurement).
 * @param timeout s. @return the last value of done().
 */
inline bool waitFor(double timeout, const std::function<bool()>& done)
{
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!done())
  {
    if (std::chrono::steady_clock::now() >= deadline)
      return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// @brief What a command printed (stdout and stderr, non-empty lines) and its exit status.
struct CommandResult
{
  int exit_code = -1;  ///< the exit status, 128 + signal when killed, -1 when it could not run
  std::vector<std::string> lines;
};

/// @brief Runs cmd with /bin/sh, stderr joined to stdout, and waits for it to end.
inline CommandResult runCommand(const std::string& cmd)
{
  CommandResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr)
    return r;
  char buf[1024];
  while (fgets(buf, sizeof(buf), p) != nullptr)
  {
    std::string line(buf);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
      line.pop_back();
    if (!line.empty())
      r.lines.push_back(line);
  }
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

/// @return heap allocations (operator new calls) so far in this process;
/// defined by alloc_counter.cpp, which a test binary links to count them.
std::uint64_t allocationCount();

}  // namespace test
}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_TEST_UTIL_H
