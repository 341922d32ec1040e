# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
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
  src/protocol/line_speed.cpp
  src/protocol/replies.cpp
  src/protocol/scan_assembler.cpp
  src/protocol/scan_timing.cpp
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
  catkin_add_gtest(test_codec test/test_codec.cpp test/test_codec_corpus.cpp test/alloc_counter.cpp)
  target_link_libraries(test_codec sick_lms_protocol)
  target_compile_definitions(test_codec PRIVATE SICK_LMS_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_scan_timing test/test_scan_timing.cpp)
  target_link_libraries(test_scan_timing sick_lms_protocol)
endif()
# ---- end of protocol core section ----

# ---- device emulator: ROS-free core library, executable with a thin ROS wrapper ----
add_library(sick_lms_emulator
  src/emulator/emulator.cpp
  src/emulator/emulator_device.cpp
  src/emulator/orchard_scene.cpp
  src/emulator/pty_link.cpp
  src/emulator/wire_pacer.cpp
)
target_include_directories(sick_lms_emulator PUBLIC include)
target_compile_options(sick_lms_emulator PRIVATE -Wall -Wextra)
target_link_libraries(sick_lms_emulator sick_lms_protocol Threads::Threads)

add_executable(lms2xx_emulator src/emulator/emulator_main.cpp src/emulator/emulator_params.cpp
  src/emulator/emulator_ros.cpp)
target_include_directories(lms2xx_emulator SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(lms2xx_emulator sick_lms_emulator ${catkin_LIBRARIES})
add_dependencies(lms2xx_emulator ${catkin_EXPORTED_TARGETS})

install(TARGETS lms2xx_emulator sick_lms_emulator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_emulator test/test_emulator.cpp TIMEOUT 90)
  target_link_libraries(test_emulator sick_lms_emulator sick_lms_protocol)
  catkin_add_gtest(test_emulator_device test/test_emulator_device.cpp)
  target_link_libraries(test_emulator_device sick_lms_emulator sick_lms_protocol)
  catkin_add_gtest(test_pty_link test/test_pty_link.cpp)
  target_link_libraries(test_pty_link sick_lms_emulator sick_lms_protocol)

  catkin_add_gtest(test_emulator_cli test/test_emulator_cli.cpp TIMEOUT 60)
  target_link_libraries(test_emulator_cli sick_lms_protocol)
  target_compile_definitions(test_emulator_cli PRIVATE LMS2XX_EMULATOR="$<TARGET_FILE:lms2xx_emulator>")
  add_dependencies(test_emulator_cli lms2xx_emulator)
endif()
# ---- end of device emulator section ----

# ---- decode benchmark (bench/run_bench) ----
add_executable(lms_decode_bench bench/decode_bench.cpp)
target_link_libraries(lms_decode_bench sick_lms_protocol)
install(TARGETS lms_decode_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS bench/run_bench fuzz/run.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# ---- end of decode benchmark section ----

# ---- driver: serial port, state machine, ROS wrapper, nodelet, node (driver section) ----
# ROS-free: serial port + LmsDriver state machine on top of the protocol core.
add_library(${PROJECT_NAME}_core
  src/arrival_clock.cpp
  src/bad_parameter.cpp
  src/connect_sequence.cpp
  src/lms_driver.cpp
  src/lms_link.cpp
  src/serial_port.cpp
  src/stamp_clock.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)
target_link_libraries(${PROJECT_NAME}_core sick_lms_protocol Threads::Threads)

# ROS wrapper, nodelet plugin and the node that loads it.
add_library(${PROJECT_NAME}_nodelet src/ros/lms_driver_nodelet.cpp src/ros/lms_driver_ros.cpp)
target_include_directories(${PROJECT_NAME}_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(lms_driver_node src/ros/lms_driver_node.cpp)
target_include_directories(lms_driver_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(lms_driver_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})

# The manager the driver and its neighbours load into (src/ros/lms_manager.cpp says why
# it is not nodelet's own).
add_executable(lms_manager src/ros/lms_manager.cpp)
target_include_directories(lms_manager SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(lms_manager ${catkin_LIBRARIES})

install(TARGETS lms_driver_node lms_manager ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_serial_port test/test_serial_port.cpp)
  target_link_libraries(test_serial_port ${PROJECT_NAME}_core util)
  catkin_add_gtest(test_stamp_clock test/test_stamp_clock.cpp)
  target_link_libraries(test_stamp_clock ${PROJECT_NAME}_core)
  catkin_add_gtest(test_device_status test/test_device_status.cpp)
  target_link_libraries(test_device_status ${PROJECT_NAME}_core)
  catkin_add_gtest(test_arrival_clock test/test_arrival_clock.cpp test/alloc_counter.cpp)
  target_link_libraries(test_arrival_clock ${PROJECT_NAME}_core)
  catkin_add_gtest(test_lms_link test/test_lms_link.cpp TIMEOUT 60)
  target_link_libraries(test_lms_link ${PROJECT_NAME}_core util)
  catkin_add_gtest(test_connect_sequence test/test_connect_sequence.cpp TIMEOUT 60)
  target_link_libraries(test_connect_sequence ${PROJECT_NAME}_core sick_lms_emulator util)

  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  add_rostest_gtest(test_driver_bad_param test/driver_bad_param.test test/test_driver_bad_param.cpp)
  target_compile_definitions(test_driver_bad_param PRIVATE LMS_DRIVER_NODE="$<TARGET_FILE:lms_driver_node>")
  target_link_libraries(test_driver_bad_param sick_lms_emulator)
  add_dependencies(test_driver_bad_param lms_driver_node ${PROJECT_NAME}_nodelet)

  # Node against lms2xx_emulator on simulated time; the client publishes /clock.
  find_package(rosgraph_msgs REQUIRED)
  add_rostest_gtest(test_driver_sim_clock test/driver_38400_sim_clock.test test/test_driver_sim_clock.cpp)
  target_include_directories(test_driver_sim_clock SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${rosgraph_msgs_INCLUDE_DIRS})
  target_link_libraries(test_driver_sim_clock ${catkin_LIBRARIES})
  add_dependencies(test_driver_sim_clock lms_driver_node ${PROJECT_NAME}_nodelet lms2xx_emulator)

  # LmsDriver (no ROS) against the emulator core.
  catkin_add_gtest(test_driver_emulator test/test_driver_emulator.cpp test/alloc_counter.cpp TIMEOUT 120)
  target_link_libraries(test_driver_emulator ${PROJECT_NAME}_core sick_lms_emulator)
  catkin_add_gtest(test_driver_sequence test/test_driver_sequence.cpp TIMEOUT 60)
  target_link_libraries(test_driver_sequence ${PROJECT_NAME}_core sick_lms_emulator util)

  # Node and nodelet against lms2xx_emulator on a pty, checked by a gtest client.
  catkin_add_executable_with_gtest(test_driver_ros_client test/test_driver_ros_client.cpp EXCLUDE_FROM_ALL)
  target_include_directories(test_driver_ros_client SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_driver_ros_client sick_lms_emulator ${catkin_LIBRARIES})
  if(TARGET tests)
    add_dependencies(tests test_driver_ros_client)
  endif()
  foreach(t driver_38400_node driver_38400_nodelet driver_500k_node driver_500k_nodelet
            driver_fault_crc driver_fault_unplug driver_fault_garbage)
    add_rostest(test/${t}.test
      DEPENDENCIES test_driver_ros_client lms_driver_node ${PROJECT_NAME}_nodelet lms2xx_emulator)
  endforeach()
  # The manager killed and respawned, the driver reloaded (a Python check node).
  add_rostest(test/manager_restart.test DEPENDENCIES lms_manager ${PROJECT_NAME}_nodelet lms2xx_emulator)
endif()
# ---- end of driver section ----

# ---- device emulator as a ROS node: rostest (rostest is found in the driver section) ----
if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_emulator_ros test/emulator_ros.test test/test_emulator_ros.cpp)
  target_include_directories(test_emulator_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_emulator_ros sick_lms_emulator ${catkin_LIBRARIES})
  add_dependencies(test_emulator_ros lms2xx_emulator)

  # config/lms_driver.yaml and config/lms2xx_emulator.yaml state the nodes' defaults.
  add_rostest_gtest(test_defaults test/defaults.test test/test_defaults.cpp src/emulator/emulator_params.cpp)
  target_include_directories(test_defaults PRIVATE src/emulator)
  target_include_directories(test_defaults SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_defaults ${PROJECT_NAME}_nodelet sick_lms_emulator ${catkin_LIBRARIES})
endif()
# ---- end of device emulator rostest section ----
