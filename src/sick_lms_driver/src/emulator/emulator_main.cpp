/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// lms2xx_emulator: an emulated SICK LMS 2xx on a pseudo-terminal.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>

#include "emulator_ros.h"
#include "sick_lms_driver/emulator.h"

namespace
{

volatile std::sig_atomic_t g_stop = 0;

void onSignal(int) { g_stop = 1; }

void usage()
{
  std::cerr << "usage: lms2xx_emulator --link PATH [options]\n"
               "       lms2xx_emulator --ros [options]   (ROS node; private param ~link)\n"
               "  --link PATH          symlink to create for the pty slave (replaces a stale link)\n"
               "  --type STRING        type string answered to 3Ah (default \"LMS291;S05;V02.10 \")\n"
               "  --baud N             rate the device starts at: 9600|19200|38400|500000 (default 9600)\n"
               "  --address N          unit address 0..127 (default 0)\n"
               "  --corrupt-every N    corrupt the CRC of every Nth B0h telegram\n"
               "  --drop-bytes P       drop each sent byte with probability P\n"
               "  --garbage-every N    inject a garbage burst (with stray 06/15) before every Nth B0h telegram\n"
               "  --unplug-at S        close the pty S seconds after start ...\n"
               "  --unplug-for T       ... for T seconds (default 1), then re-create and re-link it\n"
               "  --seed N             random seed (default 1)\n"
               "  --power-on           send the 90h power-on telegram at start\n"
               "  --status-flags N     OR N into every status byte: 0x80 pollution, 0x40 implausible values,\n"
               "                       0x01-0x04 error level (default 0)\n"
               "  --refuse-baud N      answer a switch to N Bd with A0h 02 (not possible), e.g. 500000\n"
               "  --ros                run as a ROS node (also implied by __name:= remappings)\n";
}

bool parse(int argc, char** argv, sick_lms_driver::EmulatorOptions* o, bool* ros_mode)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char*
    {
      if (i + 1 >= argc)
      {
        std::cerr << "lms2xx_emulator: " << name << " needs a value\n";
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
    try
    {
      if (a == "--help" || a == "-h")
      {
        usage();
        std::exit(0);
      }
      else if (a == "--ros")
        *ros_mode = true;
      else if (a.rfind("__", 0) == 0 || a.find(":=") != std::string::npos)
        *ros_mode = *ros_mode || a.rfind("__name:=", 0) == 0;  // ROS remappings, consumed by ros::init
      else if (a == "--power-on")
        o->send_power_on = true;
      else if (a == "--link" && (v = value("--link")))
        o->link = v;
      else if (a == "--type" && (v = value("--type")))
        o->type = v;
      else if (a == "--baud" && (v = value("--baud")))
        o->baud = static_cast<uint32_t>(std::stoul(v));
      else if (a == "--address" && (v = value("--address")))
        o->address = static_cast<uint8_t>(std::stoul(v));
      else if (a == "--corrupt-every" && (v = value("--corrupt-every")))
        o->corrupt_every = static_cast<uint32_t>(std::stoul(v));
      else if (a == "--drop-bytes" && (v = value("--drop-bytes")))
        o->drop_bytes = std::stod(v);
      else if (a == "--garbage-every" && (v = value("--garbage-every")))
        o->garbage_every = static_cast<uint32_t>(std::stoul(v));
      else if (a == "--unplug-at" && (v = value("--unplug-at")))
        o->unplug_at = std::stod(v);
      else if (a == "--unplug-for" && (v = value("--unplug-for")))
        o->unplug_for = std::stod(v);
      else if (a == "--status-flags" && (v = value("--status-flags")))
      {
        const unsigned long f = std::stoul(v, nullptr, 0);
        if (f > 0xFF || (f & ~static_cast<unsigned long>(sick_lms_driver::kStatusFlagsMask)) != 0)
        {
          std::cerr << "lms2xx_emulator: --status-flags must use only bits 0xC7, got " << v << "\n";
          return false;
        }
        o->status_flags = static_cast<uint8_t>(f);
      }
      else if (a == "--refuse-baud" && (v = value("--refuse-baud")))
        o->refuse_baud = static_cast<uint32_t>(std::stoul(v));
      else if (a == "--seed" && (v = value("--seed")))
        o->seed = static_cast<uint32_t>(std::stoul(v));
      else
      {
        if (v == nullptr && a.rfind("--", 0) == 0 && i < argc)
          std::cerr << "lms2xx_emulator: unknown or incomplete option " << a << "\n";
        return false;
      }
    }
    catch (const std::exception&)
    {
      std::cerr << "lms2xx_emulator: bad value for " << a << "\n";
      return false;
    }
  }
  if (o->drop_bytes < 0.0 || o->drop_bytes > 1.0)
  {
    std::cerr << "lms2xx_emulator: --drop-bytes must be in [0, 1]\n";
    return false;
  }
  if (o->address > 127)
  {
    std::cerr << "lms2xx_emulator: --address must be 0..127\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv)
{
  sick_lms_driver::EmulatorOptions options;
  bool ros_mode = false;
  if (!parse(argc, argv, &options, &ros_mode))
  {
    usage();
    return 2;
  }
  if (ros_mode)
    return sick_lms_driver::runRosEmulator(argc, argv, options);
  if (options.link.empty())
  {
    std::cerr << "lms2xx_emulator: --link PATH is required\n";
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  sick_lms_driver::Lms2xxEmulator emulator(options);
  std::string error;
  if (!emulator.start(&error))
  {
    std::cerr << "lms2xx_emulator: " << error << "\n";
    return 1;
  }
  std::cerr << "lms2xx_emulator: " << options.link << " -> " << emulator.slaveName() << " at " << options.baud
            << " Bd\n";
  while (!g_stop)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  emulator.stop();
  return 0;
}
