# Scanner mounting calibration: pose of the laser frame in the gps_antenna
# frame, as written by `rosrun orchard_perception calibrate_lms` (see the
# orchard_perception README, "Calibration"). mount_tf_publisher composes it
# with gps_antenna from tractor.yaml into the static tf base_link -> laser.
# REP 103: x forward, y left, yaw counter-clockwise (deg). z is measured by
# hand (the wall calibration is planar).
#
# These values are the paper's published result (Barawid et al. 2007:
# a = -0.056 m, b = 2.57 m, delta = 2.8 deg), not a calibration of this
# tractor; replace them with the tool's output after the wall survey.
laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70, yaw_deg: 2.8}
# The same mount in the paper's eq. (10), a cos(psi) + b sin(psi) = E - D,
# with psi = eta - nu CCW and signed distances: a = y (lateral, positive
# left), b = x (forward), delta = yaw (CCW).
paper: {a: -0.056, b: 2.57, delta_deg: 2.8}
