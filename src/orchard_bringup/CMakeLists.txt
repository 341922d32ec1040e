cmake_minimum_required(VERSION 3.0.2)
project(orchard_bringup)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/orchard_sim scripts/run_trials
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
