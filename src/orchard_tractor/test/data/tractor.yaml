# A test tractor: the values of orchard_bringup/config/tractor.yaml (the
# tests of this package do not read another package's config).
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
gps_antenna: {x: 0.30, y: 0.0, z: 2.40}
