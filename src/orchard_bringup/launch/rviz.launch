<?xml version="1.0"?>
<!-- rviz with the orchard configuration. On an operator machine:
     ROS_MASTER_URI=http://tractor:11311 ROS_IP=<this machine> roslaunch orchard_bringup rviz.launch -->
<launch>
  <arg name="config" default="$(find orchard_bringup)/config/orchard.rviz"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
</launch>
