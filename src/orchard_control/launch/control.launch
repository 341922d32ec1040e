<launch>
  <!-- AR filter and row controller. tractor_config: path of the tractor's
       tractor.yaml (orchard_bringup/config/tractor.yaml on this tractor). -->
  <arg name="tractor_config" doc="path of tractor.yaml (required)"/>
  <arg name="filter" default="true"/>
  <node pkg="orchard_control" type="ar_filter" name="ar_filter" output="screen">
    <rosparam command="load" file="$(find orchard_control)/config/ar_filter.yaml"/>
    <param name="enabled" value="$(arg filter)"/>
  </node>
  <node pkg="orchard_control" type="row_controller" name="row_controller" output="screen">
    <rosparam command="load" file="$(find orchard_control)/config/row_controller.yaml"/>
    <param name="tractor_config" value="$(arg tractor_config)"/>
  </node>
</launch>
