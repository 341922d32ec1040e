<?xml version="1.0"?>
<package format="3">
  <name>sick_lms_driver</name>
  <version>0.1.0</version>
  <description>
    Driver for the SICK LMS 2xx laser scanners (LMS200/211/220/221/291) on
    RS-232/RS-422: the telegram protocol library, a nodelet and node that
    publish sensor_msgs/LaserScan with reconnect and diagnostics, and a device
    emulator on a pseudo-terminal.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_updater</depend>

  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>rospkg</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
