# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.0.2)
project(orchard_control)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/ar_filter scripts/row_controller scripts/e_stop_source
  scripts/block_mission scripts/drive_block scripts/arm_when_ready
  bench/run_bench
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  add_rostest(test/ar_filter.test)
  add_rostest(test/bad_params.test)
  add_rostest(test/controller_timing_stale.test)
  add_rostest(test/controller_stale_sim_time.test)
  add_rostest(test/controller_timing_gap.test)
  add_rostest(test/controller_timing_e_stop.test)
  add_rostest(test/controller_timing_heartbeat.test)
  add_rostest(test/controller_restart.test)
  add_rostest(test/controller_timing_clock_jump.test)
  add_rostest(test/controller_timing_obstacle.test)
  add_rostest(test/controller_timing_lane_not_found.test)
  add_rostest(test/controller_timing_arming.test)
  add_rostest(test/controller_timing_reconfigure.test)
endif()
