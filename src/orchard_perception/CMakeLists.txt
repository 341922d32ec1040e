# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.0.2)
project(orchard_perception)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The catkin packages built against, which users of this package get too.
set(ROS_DEPENDENCIES
  cv_bridge
  diagnostic_updater
  geometry_msgs
  nodelet
  orchard_msgs
  pluginlib
  roscpp
  sensor_msgs
  std_msgs
  tf2
  tf2_ros
  visualization_msgs
)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPENDENCIES})
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED)

# Python package orchard_perception (the mounting calibration): setup.py
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES orchard_row_detector row_detector_nodelet
  CATKIN_DEPENDS ${ROS_DEPENDENCIES}
  DEPENDS OpenCV
)

include_directories(include ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# ---- ROS-free core: rasteriser, Hough line finder, row detector and its parts ----
add_library(orchard_row_detector
  src/consistency_gate.cpp
  src/corridor_obstacle_finder.cpp
  src/ground_projection.cpp
  src/line_finder.cpp
  src/line_geometry.cpp
  src/row_detector.cpp
  src/row_width_tracker.cpp
  src/scan_rasterizer.cpp
)
target_link_libraries(orchard_row_detector ${OpenCV_LIBRARIES})

# ---- ROS wrapper + nodelet, and the node that loads it ----
add_library(row_detector_nodelet
  src/row_detector_nodelet.cpp
  src/row_detector_ros.cpp
)
add_dependencies(row_detector_nodelet ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(row_detector_nodelet orchard_row_detector ${catkin_LIBRARIES})

add_executable(row_detector_node src/row_detector_node.cpp)
target_link_libraries(row_detector_node ${catkin_LIBRARIES})

# ---- Benchmark (make bench: bench/run_bench) ----
add_executable(bench_row_detector bench/bench_row_detector.cpp)
target_link_libraries(bench_row_detector orchard_row_detector)

install(TARGETS bench_row_detector orchard_row_detector row_detector_node row_detector_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(FILES nodelets.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(PROGRAMS bench/run_bench
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# ---- Tests ----
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  roslaunch_add_file_check(launch)

  catkin_add_gtest(test_row_detector
    test/alloc_counter.cpp
    test/test_consistency_gate.cpp
    test/test_corridor_obstacle_finder.cpp
    test/test_ground_projection.cpp
    test/test_line_geometry.cpp
    test/test_row_detector.cpp
    test/test_row_width_tracker.cpp
  )
  target_link_libraries(test_row_detector orchard_row_detector)

  # Scans recorded in generated orchards, where obstacles were reported that were not there.
  catkin_add_gtest(test_family_scans test/test_family_scans.cpp)
  target_compile_definitions(test_family_scans PRIVATE
    FAMILY_SCANS="${CMAKE_CURRENT_SOURCE_DIR}/test/data/family_scans.txt")
  target_link_libraries(test_family_scans orchard_row_detector)

  # The detector's whole output on a fixed scan sequence, against the recorded one.
  catkin_add_gtest(test_row_detector_golden test/test_row_detector_golden.cpp)
  target_compile_definitions(test_row_detector_golden PRIVATE
    ROW_DETECTOR_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/test/data/row_detector_golden.txt")
  target_link_libraries(test_row_detector_golden orchard_row_detector)

  # Test helper node: synthetic orchard scans for the rostests (also handy for demos).
  add_executable(synthetic_scan_publisher test/synthetic_scan_publisher.cpp)
  target_link_libraries(synthetic_scan_publisher orchard_row_detector ${catkin_LIBRARIES})
  install(TARGETS synthetic_scan_publisher RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  add_rostest_gtest(test_row_detector_nodelet test/row_detector_nodelet.test test/test_row_detector_ros.cpp)
  add_dependencies(test_row_detector_nodelet
    ${${PROJECT_NAME}_EXPORTED_TARGETS} row_detector_nodelet row_detector_node synthetic_scan_publisher)
  target_link_libraries(test_row_detector_nodelet ${catkin_LIBRARIES})
  add_rostest(test/row_detector_no_tf.test DEPENDENCIES test_row_detector_nodelet)
  add_rostest(test/row_detector_node.test DEPENDENCIES test_row_detector_nodelet)
  add_rostest(test/row_detector_unreadable.test DEPENDENCIES test_row_detector_nodelet)
  add_rostest(test/row_detector_imu.test DEPENDENCIES test_row_detector_nodelet)
  add_rostest(test/row_detector_imu_frame.test DEPENDENCIES test_row_detector_nodelet)
  add_rostest(test/test_mount_tf.test)

  add_rostest_gtest(test_row_detector_bad_param test/row_detector_bad_param.test test/test_row_detector_bad_param.cpp)
  target_compile_definitions(test_row_detector_bad_param PRIVATE ROW_DETECTOR_NODE="$<TARGET_FILE:row_detector_node>")
  add_dependencies(test_row_detector_bad_param row_detector_node row_detector_nodelet)
endif()

# Scanner mounting calibration tool and the static mount tf publisher.
catkin_install_python(PROGRAMS scripts/calibrate_lms scripts/mount_tf_publisher
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Wall line of each scan of a bag, for calibrate_lms --bag.
find_package(rosbag REQUIRED)
add_executable(fit_wall_lines tools/fit_wall_lines.cpp)
target_include_directories(fit_wall_lines SYSTEM PRIVATE ${rosbag_INCLUDE_DIRS})
target_link_libraries(fit_wall_lines orchard_row_detector ${rosbag_LIBRARIES} ${catkin_LIBRARIES})
install(TARGETS fit_wall_lines RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
