<?xml version="1.0"?>
<package format="3">
  <name>orchard_rviz</name>
  <version>0.1.0</version>
  <description>
    The operator's rviz panel for the orchard tractor (orchard_rviz/OperatorPanel):
    the row controller's state, stop and latched reasons, mode, lane, speed,
    estimate age and confidence, with Arm, Pause, Resume and Stop buttons and
    the speed set-point. A Qt-free core (texts, button enablement) and the
    rviz::Panel around it.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>qtbase5-dev</build_depend>
  <exec_depend>libqt5-widgets</exec_depend>

  <depend>roscpp</depend>
  <depend>rviz</depend>
  <depend>pluginlib</depend>
  <depend>std_srvs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>orchard_msgs</depend>

  <test_depend>gtest</test_depend>

  <export>
    <rviz plugin="${prefix}/plugin_description.xml"/>
  </export>
</package>
