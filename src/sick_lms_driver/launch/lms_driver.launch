<!-- SICK LMS 2xx driver: one node publishing scan (sensor_msgs/LaserScan) in frame "laser". -->
<launch>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="baud" default="38400"/>
  <arg name="frame_id" default="laser"/>
  <arg name="angle" default="180"/>
  <arg name="resolution" default="1.0"/>
  <arg name="units" default="cm"/>
  <arg name="time_offset" default="0.0"/>

  <node pkg="sick_lms_driver" type="lms_driver_node" name="lms_driver" output="screen" required="true">
    <rosparam command="load" file="$(find sick_lms_driver)/config/lms_driver.yaml"/>
    <param name="serial_port" value="$(arg port)"/>
    <param name="serial_baud" value="$(arg baud)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="angle" value="$(arg angle)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="units" value="$(arg units)"/>
    <param name="time_offset" value="$(arg time_offset)"/>
  </node>
</launch>
