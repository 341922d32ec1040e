<?xml version="1.0"?>
<!-- The nodes of tractor.launch in the namespace it includes this in, with all of its
     arguments (pass_all_args: see tractor.launch for what each one means). -->
<launch>
  <!-- from tractor.launch (pass_all_args) -->
  <arg name="bag"/>
  <arg name="e_stop_source"/>
  <arg name="pose_topic"/>
  <arg name="record"/>
  <arg name="rviz"/>

  <!-- port, baud, speed, time_offset, calibration, tractor_config, ns and
       frame_prefix are stack.launch's arguments of the same names -->
  <include file="$(find orchard_bringup)/launch/include/stack.launch" pass_all_args="true"/>

  <node if="$(arg e_stop_source)" pkg="orchard_control" type="e_stop_source" name="e_stop_source"/>

  <include if="$(arg record)" file="$(find orchard_bringup)/launch/include/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="pose_topic" value="$(arg pose_topic)"/>
  </include>

  <include if="$(arg rviz)" file="$(find orchard_bringup)/launch/rviz.launch"/>
</launch>
