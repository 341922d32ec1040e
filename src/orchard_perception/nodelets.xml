<library path="lib/librow_detector_nodelet">
  <class name="orchard_perception/RowDetectorNodelet" type="orchard_perception::RowDetectorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Finds the two tree rows of an orchard lane in each laser scan (rasterised grid or polar Hough,
      robust least-squares refinement) and publishes orchard_msgs/RowEstimate, rviz markers and
      the debug grid.
    </description>
  </class>
</library>
