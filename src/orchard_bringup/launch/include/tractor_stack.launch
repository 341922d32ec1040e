<?xml version="1.0"?>
<!-- The nodes of tractor.launch in the namespace it includes this in, with all of its
     arguments (pass_all_args: see tractor.launch for what each one means). -->
<launch>
  <!-- "P/" or "" -->
  <arg name="fp" value="$(eval frame_prefix.strip('/') + '/' if frame_prefix.strip('/') else '')"/>

  <include file="$(find orchard_bringup)/launch/include/stack.launch">
    <arg name="port" value="$(arg port)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="time_offset" value="$(arg time_offset)"/>
    <arg name="calibration" value="$(arg calibration)"/>
    <arg name="tractor_config" value="$(arg tractor_config)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
  </include>

  <node if="$(arg e_stop_source)" pkg="orchard_control" type="e_stop_source" name="e_stop_source"/>

  <include if="$(arg record)" file="$(find orchard_bringup)/launch/include/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="pose_topic" value="$(arg pose_topic)"/>
  </include>

  <include if="$(arg rviz)" file="$(find orchard_bringup)/launch/rviz.launch"/>
</launch>
