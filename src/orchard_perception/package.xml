<?xml version="1.0"?>
<package format="3">
  <name>orchard_perception</name>
  <version>0.1.0</version>
  <description>
    Tree-row detection for orchard lanes from a 2D laser scan: a rasterised
    scan grid and Hough transform give the left and right row lines, the
    lateral and heading error (RowEstimate), rviz markers, and the scanner
    mounting calibration against a surveyed wall.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <depend>orchard_msgs</depend>

  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_updater</depend>
  <depend>cv_bridge</depend>
  <depend>libopencv-dev</depend>
  <depend>eigen</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>orchard_tractor</exec_depend>
  <depend>rosbag</depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
