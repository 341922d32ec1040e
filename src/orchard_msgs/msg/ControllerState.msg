# The row controller's state (orchard_control row_controller, topic
# row_controller/state): published at once on every change of state, reason
# or latch, and at 1 Hz otherwise. The stop table is in orchard_control's
# README.

# stamp: ROS time of the control cycle that produced it.
std_msgs/Header header

# waiting | running | gap | stopping | stopped
string state
# row (following the lane) | path (a mission's headland turn) | hold (a
# mission holds the tractor); always row without a mission (~guided false).
string mode
# Why the speed is limited to zero now: "" (none), no_estimate,
# lane_not_found, stale, gap, e_stop, obstacle, row_end, hold, not_armed.
string reason
# One line on the reason, e.g. "estimate 0.412 s old (max_age 0.300 s)".
string detail
# The latched stop that only ~resume clears, or "": e_stop, obstacle,
# row_end, and the faults stale, gap, lane_not_found.
string latched
# Whether the operator has armed the controller (~arm); false after ~stop
# and at start-up.
bool armed

# m/s, the commanded speed (cmd_vel linear.x; negative: reverse).
float64 speed
# m/s, the speed set-point (~speed).
float64 speed_setpoint
# rad, the commanded front-wheel angle, + left.
float64 steering_angle
# m, travel counted by the odometer since start-up.
float64 odometer
# s, age of the newest estimate (NaN: none yet).
float64 estimate_age
