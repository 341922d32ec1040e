<?xml version="1.0"?>
<!-- The same stack as tractor.launch against the orchard simulator: the
     simulator ray-casts the scan, the LMS emulator encodes it as telegrams on
     a pseudo-terminal and the real driver decodes them.
     roslaunch orchard_bringup sim.launch world:=... speed:=1.0 rviz:=true -->
<launch>
  <arg name="world" default="$(find orchard_sim)/worlds/default.yaml" doc="world file"/>
  <arg name="tractor_config" default="$(find orchard_bringup)/config/tractor.yaml"
       doc="tractor geometry, steering and antenna mount (the simulator's and the stack's)"/>
  <arg name="calibration" default="$(find orchard_bringup)/config/calibration.yaml"
       doc="scanner mounting calibration (where the simulator puts the laser, and the stack's tf)"/>
  <arg name="speed" default="0.36" doc="m/s, driving speed along the lane"/>
  <arg name="record" default="false"
       doc="record what the evaluation needs (run_trials --from-bag) to a bag; the simulator
            then also publishes its ground truth as the surveyed pose on pose_topic"/>
  <arg name="bag" default="/tmp/orchard_run" doc="bag path prefix (the date is appended)"/>
  <arg name="pose_topic" default="gps/odometry" doc="surveyed pose of base_link"/>
  <arg name="rviz" default="false" doc="open rviz"/>
  <arg name="time_scale" default="1.0" doc="simulated seconds per wall second"/>
  <arg name="imu" default="true"
       doc="the detector projects each scan with the simulated chassis' roll and pitch (imu/data)"/>
  <arg name="resolution" default=""
       doc="deg, the driver's angular resolution (1.0 | 0.5 | 0.25); empty: driver.yaml's (1.0).
            The emulator answers at the driver's resolution whatever the world's;
            run_trials gives the world's scanner.resolution_deg"/>
  <arg name="baud" default="500000" doc="emulated serial rate: 9600 | 19200 | 38400 | 500000"/>
  <arg name="unit_baud" default="$(arg baud)"
       doc="rate the emulated unit starts at (9600 as after power-on; the driver switches it)"/>
  <arg name="refuse_baud" default="0"
       doc="the emulated unit answers a switch to this rate with 'not possible' (0: none), as a
            serial adapter that cannot run it; e.g. 500000 makes the driver fall back to 38400"/>
  <arg name="status_flags" default="0"
       doc="emulated status-byte fault bits at start (0x80 pollution, 0x40 implausible values);
            at run time publish std_msgs/UInt8 on lms2xx_emulator/status_flags"/>
  <arg name="use_sim_time" default="true" doc="run every node on the simulator's /clock"/>
  <arg name="ns" default=""
       doc="namespace of the whole stack (topics, nodes, services, parameters); empty: the root"/>
  <arg name="frame_prefix" default=""
       doc="tf frames PREFIX/map, PREFIX/odom, PREFIX/base_link, PREFIX/laser, ...; empty: map, odom, ..."/>
  <arg name="link" default="$(eval '/tmp/orchard_lms_' + (ns.strip('/').replace('/', '_') + '_' if ns.strip('/') else '') + anon('link'))"
       doc="path of the emulator's pty link"/>
  <arg name="time_offset" default="0.0" doc="s, latency subtracted from the scan stamps"/>
  <arg name="path" default="true" doc="record the driven path on driven_path"/>
  <arg name="e_stop_source" default="true"
       doc="run the e-stop heartbeat here (false: a test or the operator provides it)"/>
  <arg name="mission" default="false"
       doc="drive the world's block (its block key) with block_mission: send a DriveBlock goal
            (rosrun orchard_control drive_block) to start; the goal arms the controller"/>
  <arg name="turn_speed" default="$(arg speed)" doc="m/s on the headland turns of a block"/>
  <arg name="arm" default="$(eval not mission)"
       doc="arm the controller once the lane is in sight (arm_when_ready, the simulated
            operator); false: nothing moves until row_controller/arm is called"/>

  <!-- derived from the arguments above, for include/sim_stack.launch -->
  <!-- "P/" or "" -->
  <arg name="fp" value="$(eval frame_prefix.strip('/') + '/' if frame_prefix.strip('/') else '')"/>
  <!-- on sim time the emulator paces its line in simulated seconds -->
  <arg name="line_clock" value="$(eval 'ros' if use_sim_time else 'wall')"/>
  <!-- the heartbeat's liveness is a wall-clock matter (a link, a process):
       faster than real time the same wall-clock slack is time_scale times
       more simulated seconds -->
  <arg name="e_stop_timeout" value="$(eval max(0.5, 0.5 * float(arg('time_scale'))))"/>
  <arg name="mission_file" value="$(eval arg('world') if mission else '')"/>

  <!-- global: every node of every stack on one master runs on one clock (two
       simulators on one master: use_sim_time:=false, each on wall time) -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <!-- the stack in ns, or at the root (a group's ns may not be empty): an
       including file's own namespace is kept either way -->
  <include unless="$(eval ns.strip('/') != '')" file="$(dirname)/include/sim_stack.launch" pass_all_args="true"/>
  <group if="$(eval ns.strip('/') != '')" ns="$(arg ns)">
    <include file="$(dirname)/include/sim_stack.launch" pass_all_args="true"/>
  </group>
</launch>
