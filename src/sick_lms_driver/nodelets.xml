<library path="lib/libsick_lms_driver_nodelet">
  <class name="sick_lms_driver/LmsDriverNodelet" type="sick_lms_driver::LmsDriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      SICK LMS 2xx serial driver: publishes sensor_msgs/LaserScan on scan and
      /diagnostics; reconnects after a lost device.
    </description>
  </class>
</library>
