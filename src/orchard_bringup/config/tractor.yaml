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
  # The chassis and the steering as the simulator models them (the stack does
  # not read these; absent: a rigid chassis, an ideal steering, no slip).
  # A 52-56 kW tractor without axle suspension rides on its tyres: pitch and
  # roll resonances near 2 Hz, lightly damped by the tyres' rubber.
  suspension: {natural_frequency_hz: 2.0, damping_ratio: 0.2}
  # Hydraulic power steering behind a steering-angle servo: a dead band of a
  # few tenths of a degree, and play in the track-rod joints at the wheels.
  steering_deadband_deg: 0.4     # full width of the servo's dead zone
  steering_backlash_deg: 0.6     # play between the servo and the wheels
  # Side slip on a cross slope: drift angle m g / C per unit sin(slope), a
  # ~2.5 t tractor on tyres of ~120 kN/rad cornering stiffness together.
  side_slip_coefficient: 0.2
# RTK-GPS antenna on base_link (m); the laser is placed relative to it by the
# calibration result (calibration.yaml).
gps_antenna: {x: 0.30, y: 0.0, z: 2.40}
