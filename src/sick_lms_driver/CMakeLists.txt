cmake_minimum_required(VERSION 3.0.2)
project(sick_lms_driver)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib sensor_msgs diagnostic_updater)

catkin_package(
  CATKIN_DEPENDS roscpp nodelet pluginlib sensor_msgs diagnostic_updater
)

# ---- driver: serial port, state machine, ROS wrapper, nodelet, node (driver section) ----
add_library(sick_lms_serial src/serial_port.cpp)
target_include_directories(sick_lms_serial PUBLIC include)
target_compile_features(sick_lms_serial PUBLIC cxx_std_17)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_serial_port test/test_serial_port.cpp)
  target_link_libraries(test_serial_port sick_lms_serial util)
endif()
# ---- end of driver section ----
