# The lane between two straight tree rows, as seen in one laser scan.
# All values are in the reference frame named in header.frame_id (base_link
# by default): REP 103 axes, x forward, y left, angles counter-clockwise.

# stamp: acquisition time of the scan this estimate was made from.
# frame_id: the reference frame the lines are expressed in.
std_msgs/Header header

# true when a lane centreline could be found (both rows, or one row and the
# learned row width). When false, lateral_error and heading_error are NaN and
# must not be used for steering.
bool valid
# true when the left (+y) / right (-y) row line was seen in this scan.
bool left_valid
bool right_valid

# m. Where the lane centreline lies relative to the reference point (the
# origin of header.frame_id): (r_L - r_R) / 2 with r_L, r_R the perpendicular
# distances from that point to the left and right row lines, i.e. the signed
# perpendicular distance to the centreline; it equals the centreline's y at
# x = 0 times cos(heading_error). Positive: the centreline lies to the left,
# steer left.
float64 lateral_error
# rad. Angle of the row direction relative to the vehicle's x axis, in
# (-pi/2, pi/2]. Positive: the rows turn left relative to the vehicle.
float64 heading_error

# m, >= 0. Perpendicular distance from the reference point to the left /
# right row line (r_L, r_R). NaN when that row was not seen.
float64 left_distance
float64 right_distance
# rad. Direction of the left / right row line relative to the vehicle's x
# axis, counter-clockwise positive, in (-pi/2, pi/2]. NaN when not seen.
float64 left_angle
float64 right_angle

# m, > 0. Distance between the two row lines, measured perpendicular to
# them; the learned value when only one row is seen, NaN before any is known.
float64 row_width

# 0..1. Support of the detection from the Hough votes of the chosen lines
# and the agreement of the pair with the expected row width; 0 when invalid.
float64 confidence

# m, >= 0. Distance ahead along the lane centreline to where the rows end
# (the last tree seen in either row). +Inf when the rows go on past the
# scanner's view; NaN when invalid.
float64 end_of_row_distance

# m, >= 0. Distance ahead of the reference point to the nearest return inside
# the lane corridor (between the rows, in front of the vehicle). +Inf when
# the lane is clear; NaN when invalid (no corridor known: not "clear"), or,
# with valid true, when the corridor cannot be seen (unreadable beams; see
# unknown_distance). Never treat NaN as clear. Invalid, it is finite when the
# detector knows the vehicle (~vehicle) and an obstacle stands on the
# vehicle's own way straight ahead (as wide as the vehicle): the rows are out
# of sight, the obstacle is not. Never +Inf then.
float64 obstacle_distance
# m, >= 0. Distance ahead of the reference point along the lane centreline to
# where the part of the corridor that unreadable beams (NaN, -Inf, below
# range_min) hide begins; with valid true, finite exactly when
# obstacle_distance is NaN. +Inf when the corridor is readable; NaN when
# invalid, unless unreadable beams hide the vehicle's own way (see
# obstacle_distance): then where they hide it from. A publisher must set it
# (NaN when invalid and nothing is hidden): left at 0, an invalid estimate
# reads "hidden from here" and the controller stops.
float64 unknown_distance
