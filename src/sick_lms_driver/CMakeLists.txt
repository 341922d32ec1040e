cmake_minimum_required(VERSION 3.0.2)
project(sick_lms_driver)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib sensor_msgs diagnostic_updater)

catkin_package(
  CATKIN_DEPENDS roscpp nodelet pluginlib sensor_msgs diagnostic_updater
)
