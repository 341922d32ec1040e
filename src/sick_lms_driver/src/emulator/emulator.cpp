/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/emulator.h"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sick_lms_driver/line_speed.h"

namespace sick_lms_driver
{
namespace
{
constexpr double kIdlePoll = 0.02;    // longest sleep of the device loop [s]
constexpr double kRelinkRetry = 0.1;  // retry of a pty that could not be re-created [s]

double monotonicNow()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Lms2xxEmulator::Lms2xxEmulator(const EmulatorOptions& options)
  : opt_(options), device_(options, counters_), link_(options.link)
{
}

Lms2xxEmulator::~Lms2xxEmulator() { stop(); }

bool Lms2xxEmulator::start(std::string* error)
{
  if (running_.load())
    return true;
  if (opt_.link.empty())
  {
    if (error)
      *error = "no link path given";
    return false;
  }
  if (!isLmsBaud(static_cast<int>(opt_.baud)))
  {
    if (error)
      *error = "unsupported baud rate " + std::to_string(opt_.baud);
    return false;
  }
  if (!link_.create(error))
    return false;
  const double now = monotonicNow();
  device_.lineReset(now);
  device_.start(now);
  stop_flag_.store(false);
  running_.store(true);
  thread_ = std::thread([this] { run(); });
  return true;
}

void Lms2xxEmulator::stop()
{
  if (!running_.load())
    return;
  stop_flag_.store(true);
  if (thread_.joinable())
    thread_.join();
  running_.store(false);
}

void Lms2xxEmulator::setRangeSource(std::shared_ptr<RangeSource> source) { device_.setRangeSource(std::move(source)); }

void Lms2xxEmulator::unplug(double seconds) { device_.requestUnplug(seconds); }

void Lms2xxEmulator::run()
{
  double replug_at = -1.0;
  uint8_t buf[1024];
  while (!stop_flag_.load())
  {
    double now = monotonicNow();
    const double unplug_for = device_.takeUnplug(now);
    if (unplug_for >= 0.0 && link_.isOpen())
    {
      // A cable pulled, not the power: the device keeps its state.
      link_.close(true);
      replug_at = now + unplug_for;
      counters_.update([](EmulatorStats& s) { ++s.unplugs; });
    }
    if (!link_.isOpen())
    {
      if (now >= replug_at)
      {
        if (link_.create(nullptr))
          device_.lineReset(now);
        else
          replug_at = now + kRelinkRetry;
      }
      else
      {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(kIdlePoll, replug_at - now)));
      }
      continue;
    }
    double wake = device_.tick(now);
    wake = std::min(wake, device_.pump(now, link_));
    wake = std::min(wake, device_.nextUnplugAt());
    now = monotonicNow();
    const int timeout_ms = static_cast<int>(std::ceil(std::max(0.0, std::min(wake - now, kIdlePoll)) * 1000.0));
    pollfd pfd{ link_.fd(), POLLIN, 0 };
    const int pr = ::poll(&pfd, 1, timeout_ms);
    if (pr > 0 && (pfd.revents & POLLIN))
    {
      const double t = monotonicNow();
      std::size_t n = 0;
      while ((n = link_.read(buf, sizeof(buf))) > 0)
        device_.receive(buf, n, link_.hostBaud(), t);
    }
  }
  link_.close(true);
}

}  // namespace sick_lms_driver
