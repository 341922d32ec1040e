# A tractor whose GPS antenna frame is turned 4 deg on base_link: with the
# calibration below, both links of base_link -> gps_antenna -> laser carry a
# yaw (mount_agreement.test).
tractor:
  wheelbase: 2.10
  track_width: 1.40
  max_steering_angle_deg: 35.0
  max_steering_rate_deg_s: 30.0
  steering_lag_s: 0.20
  max_speed: 2.0
  max_decel: 1.0
  max_accel: 0.5
  footprint: {front: 3.20, rear: 0.60, half_width: 0.80}
gps_antenna: {x: 0.30, y: 0.10, z: 2.40, yaw_deg: 4.0}
