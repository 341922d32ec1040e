# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.0.2)
project(orchard_sim)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/${PROJECT_NAME} scripts/run_trials scripts/path_recorder
  scripts/make_world scripts/wall_survey
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY families worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/sim_imu.test)
endif()
