<?xml version="1.0"?>
<package format="3">
  <name>orchard_sim</name>
  <version>0.1.0</version>
  <description>
    The orchard simulator of orchard_nav: world files (rows of trees, weeds,
    obstacles), the ray-cast LMS 2xx scan, the tractor as a kinematic
    bicycle, the referee (collisions, lane, goal), the speed-trial runner
    that drives the whole stack through sim.launch, and the analysis and
    plots of the paper's Tables 1-2.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>orchard_msgs</exec_depend>
  <exec_depend>orchard_tractor</exec_depend>
  <exec_depend>orchard_control</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>rostest</test_depend>
</package>
