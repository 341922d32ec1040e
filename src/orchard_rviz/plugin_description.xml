<library path="lib/liborchard_rviz_panel">
  <class name="orchard_rviz/OperatorPanel" type="orchard_rviz::OperatorPanel" base_class_type="rviz::Panel">
    <description>
      The row controller's state, stop reason, latch, mode, lane, speed, estimate age and
      confidence; Arm, Pause, Resume, Stop and the speed set-point.
    </description>
  </class>
</library>
