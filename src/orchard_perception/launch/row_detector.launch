<launch>
  <!-- Row detector. With manager:="" it runs as its own node, else it is loaded
       into that nodelet manager (e.g. the one running the LMS driver). -->
  <arg name="manager" default=""/>
  <arg name="scan" default="scan"/>
  <arg name="imu" default="imu/data" doc="the chassis attitude (sensor_msgs/Imu) the scans are projected with"/>
  <arg name="method" default="grid_hough"/>
  <arg name="config" default="$(find orchard_perception)/config/row_detector.yaml"/>

  <node if="$(eval manager == '')" pkg="orchard_perception" type="row_detector_node" name="row_detector"
        output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="method" value="$(arg method)"/>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="imu/data" to="$(arg imu)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="row_detector"
        args="load orchard_perception/RowDetectorNodelet $(arg manager)" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="method" value="$(arg method)"/>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="imu/data" to="$(arg imu)"/>
  </node>
</launch>
