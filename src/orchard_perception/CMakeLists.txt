cmake_minimum_required(VERSION 3.0.2)
project(orchard_perception)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs sensor_msgs geometry_msgs visualization_msgs
  roscpp nodelet pluginlib tf2 tf2_ros diagnostic_updater cv_bridge)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED)

add_message_files(FILES RowEstimate.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs visualization_msgs
    roscpp nodelet pluginlib tf2 tf2_ros diagnostic_updater cv_bridge
)
