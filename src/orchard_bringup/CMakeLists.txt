# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.0.2)
project(orchard_bringup)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY config launch urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# stack.launch runs it with rosrun
catkin_install_python(PROGRAMS scripts/urdf_prefix
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  # include/*.launch take their port / manager from the including file
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  add_rostest(test/rviz_screenshot.test)
endif()
