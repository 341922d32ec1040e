# Scanner mounting calibration: pose of the laser frame in the gps_antenna
# frame, as written by `rosrun orchard_perception calibrate_lms`.
# REP 103: x forward, y left, yaw counter-clockwise (deg). z is measured by
# hand (the wall calibration is planar).
laser_in_antenna: {x: 2.57, y: 0.056, z: -1.70, yaw_deg: 2.8}
