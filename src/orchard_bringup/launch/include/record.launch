<?xml version="1.0"?>
<!-- Records what the evaluation of a run needs (run_trials, from-bag mode):
     the scan, the raw and filtered estimates, the commands, the controller's
     state, the diagnostics, tf, and the tractor's odometry, IMU and surveyed
     pose where there are such topics. One bag per launch. The stack's topics
     are relative (the bag of a stack in namespace ns holds /ns/scan, ...);
     /diagnostics and tf are global. -->
<launch>
  <arg name="bag" doc="path prefix of the bag (rosbag record -o: the date is appended)"/>
  <arg name="pose_topic" default="gps/odometry"
       doc="surveyed pose of base_link (nav_msgs/Odometry or geometry_msgs/PoseStamped)"/>
  <node pkg="rosbag" type="record" name="run_recorder" output="log"
        args="-o $(arg bag) --lz4 scan row_estimate row_estimate_filtered cmd_vel steering_angle
              row_controller/state /diagnostics /tf /tf_static odom imu/data $(arg pose_topic)"/>
</launch>
