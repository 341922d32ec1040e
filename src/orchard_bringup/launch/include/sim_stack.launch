<?xml version="1.0"?>
<!-- The nodes of sim.launch in the namespace it includes this in, with all of its
     arguments (pass_all_args: see sim.launch for what each one means). -->
<launch>
  <!-- from sim.launch (pass_all_args) -->
  <arg name="arm"/>
  <arg name="bag"/>
  <arg name="baud"/>
  <arg name="calibration"/>
  <arg name="e_stop_source"/>
  <arg name="e_stop_timeout"/>
  <arg name="fp"/>
  <arg name="frame_prefix"/>
  <arg name="imu"/>
  <arg name="resolution"/>
  <arg name="line_clock"/>
  <arg name="link"/>
  <arg name="mission_file"/>
  <arg name="ns"/>
  <arg name="path"/>
  <arg name="pose_topic"/>
  <arg name="record"/>
  <arg name="refuse_baud"/>
  <arg name="rviz"/>
  <arg name="speed"/>
  <arg name="status_flags"/>
  <arg name="time_offset"/>
  <arg name="time_scale"/>
  <arg name="tractor_config"/>
  <arg name="turn_speed"/>
  <arg name="unit_baud"/>
  <arg name="world"/>

  <node pkg="orchard_sim" type="orchard_sim" name="orchard_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <!-- the emulator runs on sim time and samples one sim/scan per 13.3 ms simulated
         rotation at any time scale: every scan is cast (none skipped for wall rate) -->
    <param name="max_wall_scan_rate" value="1000000.0"/>
    <param name="tractor_config" value="$(arg tractor_config)"/>
    <param name="calibration" value="$(arg calibration)"/>
    <param if="$(arg record)" name="survey_topic" value="$(arg pose_topic)"/>
    <param name="frame_id" value="$(arg fp)laser"/>
    <param name="map_frame" value="$(arg fp)map"/>
    <param name="odom_frame" value="$(arg fp)odom"/>
    <param name="base_frame" value="$(arg fp)base_link"/>
    <param name="imu_frame_id" value="$(arg fp)base_link"/>
  </node>

  <node pkg="sick_lms_driver" type="lms2xx_emulator" name="lms2xx_emulator" output="screen"
        args="--ros">
    <rosparam command="load" file="$(find sick_lms_driver)/config/lms2xx_emulator.yaml"/>
    <param name="link" value="$(arg link)"/>
    <param name="baud" value="$(arg unit_baud)"/>
    <param name="refuse_baud" value="$(arg refuse_baud)"/>
    <param name="status_flags" value="$(arg status_flags)"/>
  </node>

  <include file="$(find orchard_bringup)/launch/include/stack.launch">
    <arg name="port" value="$(arg link)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="time_offset" value="$(arg time_offset)"/>
    <arg name="line_clock" value="$(arg line_clock)"/>
    <arg name="tractor_config" value="$(arg tractor_config)"/>
    <arg name="calibration" value="$(arg calibration)"/>
    <arg name="e_stop_timeout" value="$(arg e_stop_timeout)"/>
    <arg name="mission_file" value="$(arg mission_file)"/>
    <arg name="turn_speed" value="$(arg turn_speed)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="imu" value="$(arg imu)"/>
    <arg name="resolution" value="$(arg resolution)"/>
  </include>

  <!-- the operator's e-stop heartbeat (the controller stops when it is silent);
       rosservice call e_stop_source/engage true (in ns) engages the e-stop -->
  <node if="$(arg e_stop_source)" pkg="orchard_control" type="e_stop_source" name="e_stop_source"/>

  <node if="$(arg arm)" pkg="orchard_control" type="arm_when_ready" name="arm_when_ready"/>

  <node if="$(arg path)" pkg="orchard_sim" type="path_recorder" name="path_recorder"/>

  <include if="$(arg record)" file="$(find orchard_bringup)/launch/include/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="pose_topic" value="$(arg pose_topic)"/>
    <arg name="ns" value="$(arg ns)"/>
  </include>

  <include if="$(arg rviz)" file="$(find orchard_bringup)/launch/rviz.launch"/>
</launch>
