/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

// A nodelet manager (the load_nodelet, unload_nodelet and list services and
// ~num_worker_threads of `nodelet manager`) that unloads its nodelets in order
// when it shuts down and then exits at once.
//
// Why: nodelet::Loader's destructor destroys its own mutex before the bonds of
// nodelets loaded by `nodelet load`; each bond then reports itself broken and
// unloads through the destroyed mutex (boost::lock_error, a segfault, or a
// manager that never exits, so roslaunch never respawns it). Unloading every
// nodelet while the loader is whole, and never running that destructor, ends
// the process with status 0 within the nodelets' own shutdown time.
int main(int argc, char** argv)
{
  ros::init(argc, argv, "lms_manager");
  // Owned for the life of the process on purpose: see above.
  auto* loader = new nodelet::Loader(true);
  ros::spin();
  for (const std::string& name : loader->listLoadedNodelets())
    loader->unload(name);
  std::fflush(nullptr);
  std::_Exit(EXIT_SUCCESS);
}
