<?xml version="1.0"?>
<!-- A plain tractor model for rviz. base_link is the rear-axle centre on the
     ground (REP 105); dimensions follow config/tractor.yaml (wheelbase 2.10 m,
     track 1.40 m, footprint 0.60 m behind to 3.20 m ahead of base_link).
     Every joint is fixed. The gps_antenna and laser frames are NOT part of
     this model: mount_tf_publisher publishes them from the calibration. -->
<robot name="orchard_tractor">
  <material name="tractor_green"><color rgba="0.15 0.45 0.20 1.0"/></material>
  <material name="cab_grey"><color rgba="0.55 0.60 0.62 0.6"/></material>
  <material name="tyre_black"><color rgba="0.08 0.08 0.08 1.0"/></material>

  <link name="base_link"/>

  <!-- engine hood and chassis, from the rear hitch to the front bumper -->
  <link name="body_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="3.80 0.90 0.70"/></geometry>
      <material name="tractor_green"/>
    </visual>
  </link>
  <joint name="body_joint" type="fixed">
    <parent link="base_link"/>
    <child link="body_link"/>
    <origin xyz="1.30 0 0.95" rpy="0 0 0"/>
  </joint>

  <link name="cab_link">
    <visual>
      <geometry><box size="1.20 1.20 1.00"/></geometry>
      <material name="cab_grey"/>
    </visual>
  </link>
  <joint name="cab_joint" type="fixed">
    <parent link="base_link"/>
    <child link="cab_link"/>
    <origin xyz="0.20 0 1.80" rpy="0 0 0"/>
  </joint>

  <!-- rear wheels on the rear axle (base_link), front wheels at the wheelbase -->
  <link name="rear_left_wheel_link">
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.75" length="0.40"/></geometry>
      <material name="tyre_black"/>
    </visual>
  </link>
  <joint name="rear_left_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="0 0.70 0.75"/>
  </joint>

  <link name="rear_right_wheel_link">
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.75" length="0.40"/></geometry>
      <material name="tyre_black"/>
    </visual>
  </link>
  <joint name="rear_right_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="0 -0.70 0.75"/>
  </joint>

  <link name="front_left_wheel_link">
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.45" length="0.30"/></geometry>
      <material name="tyre_black"/>
    </visual>
  </link>
  <joint name="front_left_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="2.10 0.70 0.45"/>
  </joint>

  <link name="front_right_wheel_link">
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.45" length="0.30"/></geometry>
      <material name="tyre_black"/>
    </visual>
  </link>
  <joint name="front_right_wheel_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="2.10 -0.70 0.45"/>
  </joint>
</robot>
