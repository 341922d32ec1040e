<?xml version="1.0"?>
<package format="3">
  <name>orchard_tractor</name>
  <version>0.1.0</version>
  <description>
    The tractor model of orchard_nav: the one reader of tractor.yaml
    (geometry, steering actuator, drive limits, footprint, GPS antenna) and of
    the calibrated laser mount, and the one place where base_link ->
    gps_antenna -> laser is composed. ROS-free Python, used by the
    simulator, the controller and the mount tf publisher.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
