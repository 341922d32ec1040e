<?xml version="1.0"?>
<!-- Scan to filtered row estimate: the row detector nodelet (in the given
     manager, next to the driver) and the AR filter. Shared by stack.launch
     and the recorded-scan regression test. -->
<launch>
  <arg name="manager" doc="nodelet manager holding the detector"/>
  <arg name="config_dir" default="$(find orchard_bringup)/config"/>
  <arg name="frame_prefix" default="" doc="the detector's reference_frame is PREFIX/base_link"/>
  <arg name="imu" default="true" doc="project the scans with the chassis' roll and pitch from imu/data (the detector's ~use_imu)"/>
  <arg name="tractor_config"
       doc="tractor model (tractor.yaml): the detector's ~vehicle (its front and width, for obstacles beside it and on its own way without a lane)"/>

  <!-- both respawn (see stack.launch: a dead node stops the tractor through
       the controller's stale latch; a respawned one does not restart it) -->
  <node pkg="nodelet" type="nodelet" name="row_detector" output="screen" respawn="true"
        respawn_delay="1" args="load orchard_perception/RowDetectorNodelet $(arg manager)">
    <!-- the package's full defaults, then this tractor's values -->
    <rosparam command="load" file="$(find orchard_perception)/config/row_detector.yaml"/>
    <rosparam command="load" file="$(arg config_dir)/detector.yaml"/>
    <rosparam command="load" file="$(arg tractor_config)" ns="vehicle"/>
    <param name="use_imu" value="$(arg imu)"/>
    <param name="reference_frame"
           value="$(eval (frame_prefix.strip('/') + '/' if frame_prefix.strip('/') else '') + 'base_link')"/>
  </node>

  <node pkg="orchard_control" type="ar_filter" name="ar_filter" output="screen" respawn="true"
        respawn_delay="1">
    <rosparam command="load" file="$(find orchard_control)/config/ar_filter.yaml"/>
    <rosparam command="load" file="$(arg config_dir)/ar_filter.yaml"/>
  </node>
</launch>
