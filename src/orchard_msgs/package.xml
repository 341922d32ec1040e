<?xml version="1.0"?>
<package format="3">
  <name>orchard_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages of the orchard_nav stack: RowEstimate, the lane between two tree
    rows as one laser scan shows it (lateral and heading error, row lines,
    end of row, obstacle and unknown-corridor distances); ControllerState,
    the row controller's state; Guidance, a mission's request to the row
    controller; the DriveBlock action (a block of lanes with headland turns)
    and its TurnReport.
  </description>
  <maintainer email="orchard_nav@example.com">orchard_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
