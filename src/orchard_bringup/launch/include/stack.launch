<?xml version="1.0"?>
<!-- The navigation stack shared by tractor.launch and sim.launch: scanner
     driver and row detector in one nodelet manager, AR filter, steering
     controller, mounting tfs from config, the tractor model and the
     diagnostics aggregator.

     Every node here respawns, none is required: a node that dies stops the
     tractor by itself (its estimates, or the controller's cmd_vel, go
     silent: the controller stops within max_age with reason stale and
     latches; a dead controller's silent cmd_vel makes the tractor's own
     interface brake after its 0.5 s command timeout), and a respawned node
     never restarts the tractor (the stale latch, and a respawned
     controller starts disarmed) until the operator resumes. required="true"
     would take the rest of the stack down with it, the diagnostics and the
     operator's view included. The nodelet loaders respawn with the manager:
     they exit when its bond breaks and load into the new one. -->
<launch>
  <arg name="port" doc="serial device (or emulator pty) of the LMS"/>
  <arg name="baud" default="500000" doc="serial rate: 9600 | 19200 | 38400 | 500000"/>
  <arg name="speed" default="0.36" doc="m/s, driving speed along the lane"/>
  <arg name="time_offset" default="0.0" doc="s, latency subtracted from the scan stamps"/>
  <arg name="line_clock" default="wall"
       doc="clock the scanner's line is paced on: wall (a real LMS) | ros (the emulator on sim time)"/>
  <arg name="config_dir" default="$(find orchard_bringup)/config"/>
  <arg name="resolution" default=""
       doc="deg, the scanner's angular resolution (1.0 | 0.5 | 0.25); empty: driver.yaml's"/>
  <arg name="imu" default="true"
       doc="the detector projects each scan with the chassis' roll and pitch from imu/data, when it is published"/>
  <arg name="tractor_config" default="$(arg config_dir)/tractor.yaml"/>
  <arg name="calibration" default="$(arg config_dir)/calibration.yaml"/>
  <arg name="manager" default="lms_manager"/>
  <arg name="e_stop_timeout" default="0.5"
       doc="s of e-stop heartbeat silence that stop and latch (the controller's ~e_stop_timeout)"/>
  <arg name="mission_file" default=""
       doc="a block to drive (rows + block, orchard_control's block format): runs block_mission
            (the DriveBlock action) and the controller guided by it; empty: one lane"/>
  <arg name="turn_speed" default="$(arg speed)" doc="m/s on the headland turns of a block"/>
  <arg name="ns" default=""
       doc="namespace the including file starts this stack in (tractor.launch / sim.launch ns:=);
            here it only selects the diagnostics of this stack for its aggregator"/>
  <arg name="frame_prefix" default=""
       doc="tf frames of this stack are PREFIX/base_link, PREFIX/laser, ...; empty: base_link, laser, ..."/>
  <!-- "P/" or "" -->
  <arg name="fp" value="$(eval frame_prefix.strip('/') + '/' if frame_prefix.strip('/') else '')"/>
  <!-- status names of this stack's nodes start with their namespace ("ns/node: task") -->
  <arg name="diag_ns" value="$(eval ns.strip('/') + '/' if ns.strip('/') else '')"/>

  <!-- sick_lms_driver's manager: nodelet's own crashes or hangs on shutdown with
       bonded nodelets loaded, and a hung manager is never respawned -->
  <node pkg="sick_lms_driver" type="lms_manager" name="$(arg manager)" output="screen"
        respawn="true" respawn_delay="1"/>

  <group ns="lms_driver">
    <rosparam command="load" file="$(find sick_lms_driver)/config/lms_driver.yaml"/>
    <rosparam command="load" file="$(arg config_dir)/driver.yaml"/>
    <param name="serial_port" value="$(arg port)"/>
    <param name="serial_baud" value="$(arg baud)"/>
    <param name="time_offset" value="$(arg time_offset)"/>
    <param name="line_clock" value="$(arg line_clock)"/>
    <param name="frame_id" value="$(arg fp)laser"/>
    <param if="$(eval resolution != '')" name="resolution" type="double" value="$(arg resolution)"/>
  </group>
  <!-- on sim time the driver drops (and counts) scans until /clock runs -->
  <node pkg="nodelet" type="nodelet" name="lms_driver" output="screen" respawn="true"
        respawn_delay="1" args="load sick_lms_driver/LmsDriverNodelet $(arg manager)"/>

  <include file="$(find orchard_bringup)/launch/include/rows.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="imu" value="$(arg imu)"/>
    <arg name="tractor_config" value="$(arg tractor_config)"/>
  </include>

  <node pkg="orchard_control" type="row_controller" name="row_controller" output="screen"
        respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(find orchard_control)/config/row_controller.yaml"/>
    <rosparam command="load" file="$(arg config_dir)/controller.yaml"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="tractor_config" value="$(arg tractor_config)"/>
    <param name="e_stop_timeout" value="$(arg e_stop_timeout)"/>
    <param name="guided" value="$(eval mission_file != '')"/>
  </node>

  <node if="$(eval mission_file != '')" pkg="orchard_control" type="block_mission"
        name="block_mission" output="screen" respawn="true" respawn_delay="1">
    <param name="tractor_config" value="$(arg tractor_config)"/>
    <param name="mission_file" value="$(arg mission_file)"/>
    <rosparam command="load" file="$(find orchard_control)/config/block_mission.yaml"/>
    <param name="speed" value="$(arg turn_speed)"/>
    <param name="odom_frame" value="$(arg fp)odom"/>
    <param name="base_frame" value="$(arg fp)base_link"/>
  </node>

  <node pkg="orchard_perception" type="mount_tf_publisher" name="mount_tf_publisher" output="screen"
        respawn="true" respawn_delay="1">
    <param name="tractor_config" value="$(arg tractor_config)"/>
    <param name="calibration" value="$(arg calibration)"/>
    <param name="base_frame" value="$(arg fp)base_link"/>
    <param name="antenna_frame" value="$(arg fp)gps_antenna"/>
    <param name="laser_frame" value="$(arg fp)laser"/>
  </node>

  <!-- the links named PREFIX/link (robot_state_publisher has no tf_prefix in Noetic) -->
  <param name="robot_description"
         command="rosrun orchard_bringup urdf_prefix $(find orchard_bringup)/urdf/tractor.urdf $(arg frame_prefix)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="true" respawn_delay="1"/>

  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator"
        respawn="true" respawn_delay="1">
    <!-- /diagnostics is global: this stack's statuses are the ones named
         "ns/node: ...", grouped under /ns/Scanner, /ns/Perception, ... on
         ns/diagnostics_agg; another stack's are dropped, not shown as Other -->
    <remap from="/diagnostics_agg" to="diagnostics_agg"/>
    <remap from="/diagnostics_agg/add_diagnostics" to="diagnostics_agg/add_diagnostics"/>
    <remap from="/diagnostics_toplevel_state" to="diagnostics_toplevel_state"/>
    <rosparam command="load" file="$(arg config_dir)/analyzers.yaml" subst_value="true"/>
    <rosparam if="$(eval diag_ns != '')" subst_value="true">
      base_path: $(arg ns)
      analyzers:
        other_stacks:
          type: diagnostic_aggregator/DiscardAnalyzer
          path: OtherStacks
          regex: ['(?!$(arg diag_ns)).*']
    </rosparam>
  </node>
</launch>
