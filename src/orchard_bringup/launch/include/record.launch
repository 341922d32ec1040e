<?xml version="1.0"?>
<!-- Records what the evaluation of a run needs (run_trials, from-bag mode):
     the scan, the raw and filtered estimates, the commands, the controller's
     state, the diagnostics, tf, and the tractor's odometry, IMU and surveyed
     pose where there are such topics. One bag per launch. The stack's topics
     are recorded under its namespace, fully resolved (rosbag record keeps a
     relative name as given): the bag of a stack in namespace ns holds
     /ns/scan, ...; /diagnostics and tf are global. -->
<launch>
  <arg name="bag" doc="path prefix of the bag (rosbag record -o: the date is appended)"/>
  <arg name="pose_topic" default="gps/odometry"
       doc="surveyed pose of base_link (nav_msgs/Odometry or geometry_msgs/PoseStamped)"/>
  <arg name="ns" default="" doc="the stack's namespace (empty: the root)"/>
  <!-- "/" or "/ns/" -->
  <arg name="p" value="$(eval '/' + ns.strip('/') + '/' if ns.strip('/') else '/')"/>
  <arg name="pose" value="$(eval pose_topic if pose_topic.startswith('/') else p + pose_topic)"/>
  <node pkg="rosbag" type="record" name="run_recorder" output="log"
        args="-o $(arg bag) --lz4 $(arg p)scan $(arg p)row_estimate $(arg p)row_estimate_filtered
              $(arg p)cmd_vel $(arg p)steering_angle $(arg p)row_controller/state /diagnostics /tf
              /tf_static $(arg p)odom $(arg p)imu/data $(arg pose)"/>
</launch>
