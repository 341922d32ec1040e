<?xml version="1.0"?>
<package format="3">
  <name>orchard_bringup</name>
  <version>0.1.0</version>
  <description>
    Launch files and configuration of the orchard tractor, on the machine
    (tractor.launch) and in the simulator (sim.launch): the tractor and
    calibration files, the per-node configuration, the tractor URDF and the
    rviz configuration.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>nodelet</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>orchard_rviz</exec_depend>
  <exec_depend>sick_lms_driver</exec_depend>
  <exec_depend>orchard_perception</exec_depend>
  <exec_depend>orchard_control</exec_depend>
  <exec_depend>orchard_sim</exec_depend>
  <exec_depend>rosbag</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
</package>
