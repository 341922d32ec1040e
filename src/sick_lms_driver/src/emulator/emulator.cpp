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
  : opt_(options), device_(options, counters_), link_(options.link), clock_(monotonicNow), max_sleep_(kIdlePoll)
{
}

void Lms2xxEmulator::setClock(std::function<double()> clock, double max_sleep)
{
  if (running_.load())
    return;
  clock_ = clock ? std::move(clock) : std::function<double()>(monotonicNow);
  max_sleep_ = std::max(1e-4, std::min(max_sleep, kIdlePoll));
}

double Lms2xxEmulator::now()
{
  // The device's timeline never runs backwards (a simulation reset holds it).
  last_now_ = std::max(last_now_, clock_());
  return last_now_;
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
  last_now_ = -1.0;
  t0_ = now();
  device_.lineReset(t0_);
  device_.start(t0_);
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
    double t = now();
    const double unplug_for = device_.takeUnplug(t);
    if (unplug_for >= 0.0 && link_.isOpen())
    {
      // A cable pulled, not the power: the device keeps its state.
      link_.close(true);
      replug_at = t + unplug_for;
      counters_.update([](EmulatorStats& s) { ++s.unplugs; });
    }
    if (!link_.isOpen())
    {
      if (t >= replug_at)
      {
        if (link_.create(nullptr))
          device_.lineReset(t);
        else
          replug_at = t + kRelinkRetry;
      }
      else
      {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(max_sleep_, replug_at - t)));
      }
      continue;
    }
    double wake = device_.tick(t);
    wake = std::min(wake, device_.pump(t, link_));
    wake = std::min(wake, device_.nextUnplugAt());
    t = now();
    // A clock other than the steady one may run faster than wall time: wait at most
    // max_sleep_ wall seconds before reading it again.
    const int timeout_us = static_cast<int>(std::ceil(std::max(0.0, std::min(wake - t, max_sleep_)) * 1e6));
    const int timeout_ms = (timeout_us + 999) / 1000;
    pollfd pfd{ link_.fd(), POLLIN, 0 };
    const int pr = ::poll(&pfd, 1, timeout_ms);
    if (pr > 0 && (pfd.revents & POLLIN))
    {
      const double rx = now();
      std::size_t n = 0;
      while ((n = link_.read(buf, sizeof(buf))) > 0)
        device_.receive(buf, n, link_.hostBaud(), rx);
    }
  }
  link_.close(true);
}

}  // namespace sick_lms_driver
