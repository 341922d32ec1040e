# What a mission (orchard_control block_mission) asks of the row controller
# (topic guidance; row_controller with ~guided true). Sent every control
# cycle; older than the controller's ~guidance_timeout, it stops the tractor.

# stamp: ROS time the guidance was made. frame_id: unused.
std_msgs/Header header

# row: follow the lane (the controller's own steering and stops);
# path: drive speed and steering_angle below (a headland turn on odometry);
# hold: brake to a stop and stand (reason says why).
string mode

# m/s, signed: negative is reverse (path mode).
float64 speed
# rad, front-wheel angle, + left (path mode).
float64 steering_angle
# m along the path to the first return the footprint would touch: +Inf
# clear, NaN the path cannot be seen (path mode; an obstacle stop latches).
float64 obstacle_distance

# hold mode: lane_not_found, or another word (paused, cancelled, done ...).
string reason
# One line for the operator.
string detail
