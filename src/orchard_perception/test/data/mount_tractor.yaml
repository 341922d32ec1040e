# Test tractor for mount_tf_publisher: a full tractor.yaml (the node reads it
# through orchard_tractor, strictly), with a turned antenna so that both links
# of base_link -> gps_antenna -> laser carry a yaw.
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
gps_antenna: {x: 0.30, y: 0.05, z: 2.40, yaw_deg: 5.0}
