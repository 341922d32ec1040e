<?xml version="1.0"?>
<!-- The tractor: SICK LMS 2xx on a serial port, row detector, AR filter and
     steering controller, mounting tfs from config/tractor.yaml and
     config/calibration.yaml, diagnostics on /diagnostics_agg.
     roslaunch orchard_bringup tractor.launch port:=/dev/ttyUSB0 baud:=500000
     The controller does not move without the e-stop heartbeat on e_stop
     (std_msgs/Bool, >= 10 Hz; silence for more than 0.5 s stops and latches):
     run `rosrun orchard_control e_stop_source` where the operator is, or
     bridge a radio e-stop to that topic. Nothing moves until the operator
     arms: rosservice call /row_controller/arm (or the rviz operator panel);
     a fault stop (stale, gap, lane_not_found, obstacle, e_stop) holds until
     /row_controller/resume. Every node respawns and none is required (see
     launch/include/stack.launch and the README: a dead node stops the
     tractor through the stale latch; a respawned one never restarts it).
     The tractor's steering/speed interface must brake when cmd_vel is
     silent for 0.5 s. The hardwired e-stop of the tractor stays outside the
     stack. -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="serial device of the LMS"/>
  <arg name="baud" default="500000" doc="serial rate: 9600 | 19200 | 38400 | 500000"/>
  <arg name="speed" default="0.36" doc="m/s, driving speed along the lane"/>
  <arg name="time_offset" default="0.0" doc="s, latency subtracted from the scan stamps"/>
  <arg name="imu" default="true"
       doc="the detector projects each scan with the chassis' roll and pitch from imu/data when the tractor's IMU publishes it (REP 145)"/>
  <arg name="calibration" default="$(find orchard_bringup)/config/calibration.yaml"
       doc="scanner mounting calibration (calibrate_lms output)"/>
  <arg name="tractor_config" default="$(find orchard_bringup)/config/tractor.yaml"
       doc="tractor geometry, steering and antenna mount"/>
  <arg name="record" default="false"
       doc="record what the evaluation needs (run_trials --from-bag) to a bag"/>
  <arg name="bag" default="$(env HOME)/orchard_run" doc="bag path prefix (the date is appended)"/>
  <arg name="pose_topic" default="gps/odometry"
       doc="surveyed pose of base_link, recorded for ground truth where there is one"/>
  <arg name="rviz" default="false" doc="open rviz on this machine"/>
  <arg name="ns" default=""
       doc="namespace of the whole stack (topics, nodes, services, parameters); empty: the root"/>
  <arg name="frame_prefix" default=""
       doc="tf frames PREFIX/base_link, PREFIX/laser, PREFIX/gps_antenna, ...; empty: base_link, ..."/>
  <arg name="e_stop_source" default="false"
       doc="run the e-stop heartbeat on this machine (a bench: a lost link to the operator then goes unnoticed)"/>

  <!-- the stack in ns, or at the root (a group's ns may not be empty): an
       including file's own namespace is kept either way -->
  <include unless="$(eval ns.strip('/') != '')" file="$(dirname)/include/tractor_stack.launch" pass_all_args="true"/>
  <group if="$(eval ns.strip('/') != '')" ns="$(arg ns)">
    <include file="$(dirname)/include/tractor_stack.launch" pass_all_args="true"/>
  </group>
</launch>
