cmake_minimum_required(VERSION 3.0.2)
project(orchard_perception)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs sensor_msgs geometry_msgs visualization_msgs
  roscpp nodelet pluginlib tf2 tf2_ros diagnostic_updater cv_bridge)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED)

# Python package orchard_perception (calibration, sensor mounts): setup.py
catkin_python_setup()

add_message_files(FILES RowEstimate.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs visualization_msgs
    roscpp nodelet pluginlib tf2 tf2_ros diagnostic_updater cv_bridge
)

# Scanner mounting calibration tool and the static mount tf publisher.
catkin_install_python(PROGRAMS scripts/calibrate_lms scripts/mount_tf_publisher
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/test_mount_tf.test)
endif()
