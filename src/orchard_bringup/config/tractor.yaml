# The tractor: geometry, steering actuator and where the GPS antenna sits.
# REP 103 (x forward, y left, z up) in base_link = rear-axle centre on the
# ground. Read by the simulator, the controller and the static tf publisher.
tractor:
  wheelbase: 2.10                # m, rear axle to front axle
  track_width: 1.40              # m, between wheel centres
  max_steering_angle_deg: 35.0   # front-wheel angle limit
  max_steering_rate_deg_s: 30.0  # steering actuator slew limit
  steering_lag_s: 0.20           # first-order lag of the steering actuator
  max_speed: 2.0                 # m/s
  max_decel: 1.0                 # m/s^2, braking the controller may command
  max_accel: 0.5                 # m/s^2, drive-train acceleration (simulator)
  footprint:                     # rectangle used for collision checks, m
    front: 3.20                  # from base_link to the front bumper
    rear: 0.60                   # from base_link to the rear hitch
    half_width: 0.80
# RTK-GPS antenna on base_link (m); the laser is placed relative to it by the
# calibration result (calibration.yaml).
gps_antenna: {x: 0.30, y: 0.0, z: 2.40}
