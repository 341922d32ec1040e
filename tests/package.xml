<?xml version="1.0"?>
<package format="3">
  <name>orchard_tests</name>
  <version>0.1.0</version>
  <description>
    The cross-package suites of orchard_nav: end-to-end rostests that drive
    the whole stack (simulator, LMS emulator, driver, detector, filter,
    controller), their scenario worlds, the recorded-scan regression, the soak and the
    pytest suites that join several packages. Not built by catkin: the
    workspace scripts put this folder on ROS_PACKAGE_PATH so that rostest
    finds the test nodes beside the .test files.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>orchard_bringup</test_depend>
  <test_depend>orchard_sim</test_depend>
  <test_depend>orchard_msgs</test_depend>
  <test_depend>orchard_perception</test_depend>
  <test_depend>orchard_control</test_depend>
  <test_depend>orchard_tractor</test_depend>
  <test_depend>sick_lms_driver</test_depend>
  <test_depend>orchard_rviz</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <test_depend>xdotool</test_depend>
  <test_depend>python3-scipy</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>nodelet</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
