cmake_minimum_required(VERSION 3.10)
project(sick_lms_driver)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater nodelet pluginlib roscpp sensor_msgs std_msgs)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sick_lms_protocol
  CATKIN_DEPENDS diagnostic_updater nodelet pluginlib roscpp sensor_msgs std_msgs
)

include_directories(include ${catkin_INCLUDE_DIRS})

# ---- protocol core (no ROS): CRC, framing, commands, replies, scan assembly ----
add_library(sick_lms_protocol
  src/protocol/commands.cpp
  src/protocol/crc.cpp
  src/protocol/replies.cpp
  src/protocol/scan_assembler.cpp
  src/protocol/telegram.cpp
)
target_include_directories(sick_lms_protocol PUBLIC include)
target_compile_features(sick_lms_protocol PUBLIC cxx_std_17)
target_compile_options(sick_lms_protocol PRIVATE -Wall -Wextra)

install(TARGETS sick_lms_protocol
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_codec test/test_codec.cpp)
  target_link_libraries(test_codec sick_lms_protocol)
endif()
# ---- end of protocol core section ----

# ---- driver: serial port, state machine, ROS wrapper, nodelet, node (driver section) ----
add_library(sick_lms_serial src/serial_port.cpp)
target_include_directories(sick_lms_serial PUBLIC include)
target_compile_features(sick_lms_serial PUBLIC cxx_std_17)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_serial_port test/test_serial_port.cpp)
  target_link_libraries(test_serial_port sick_lms_serial util)
endif()
# ---- end of driver section ----
