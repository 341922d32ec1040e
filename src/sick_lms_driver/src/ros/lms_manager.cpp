/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

// A nodelet manager (the load_nodelet, unload_nodelet and list services, the
// ~bond topic and ~num_worker_threads of `nodelet manager`) that unloads its
// nodelets one by one (by name) when it shuts down and then exits at once.
//
// Why: nodelet::Loader's destructor (nodelet 1.10.2) destroys its nodelet map
// before the bonds of nodelets loaded by `nodelet load`; each bond then
// reports itself broken and unloads from the destroyed map and mutex
// (ros/nodelet_core#99: boost::lock_error, a segfault, or a manager that never
// exits, so roslaunch never respawns it). Unloading every nodelet while the
// loader is whole, and never running that destructor, ends the process with
// status 0 within the nodelets' own shutdown time.
namespace
{
/// Time the nodelets together get to unload before the process is ended (s).
constexpr unsigned kUnloadLimitS = 10;
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "lms_manager");
  // Owned for the life of the process on purpose: see above.
  auto* loader = new nodelet::Loader(true);
  ros::spin();
  // A nodelet whose destructor hangs must not keep a dead manager from being
  // respawned: SIGALRM's default action ends the process.
  alarm(kUnloadLimitS);
  for (const std::string& name : loader->listLoadedNodelets())
    loader->unload(name);
  std::fflush(nullptr);
  std::_Exit(EXIT_SUCCESS);
}
