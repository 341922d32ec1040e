# row_controller parameters (private, ~name). SI units.
rate: 10.0              # Hz, control cycle
speed: 0.36             # m/s, speed set-point
max_age: 0.3            # s, an older estimate stops the tractor
future_tolerance: 0.05  # s, an estimate stamped further ahead of now is stale (a clock fault)
gap_distance: 3.0       # m, blind travel on invalid estimates before stopping
gap_steer_decay: 1.0    # m, e-folding distance of the held steering angle in a gap
max_accel: 0.5          # m/s^2
slowdown_decel: 0.5     # m/s^2, approach profile to an obstacle or the row end
stop_margin: 1.0        # m, clearance kept between the front bumper and an obstacle
row_end_offset: 0.5     # m, base_link stops this far past end_of_row_distance
row_end_blind_extra: 7.0  # m, a row end up to gap_distance + this ahead is reached blind
distance_window: 0.3    # s, obstacle/row-end distances: median over this window
confidence_full: 0.5    # confidence giving full speed
min_speed_ratio: 0.5    # speed fraction at confidence 0
lookahead_min: 2.5      # m, pure-pursuit look-ahead at standstill
lookahead_gain: 1.0     # s, look-ahead added per m/s
acquire_timeout: 2.0    # s, armed at standstill without a lane this long: lane_not_found
guidance_timeout: 0.5   # s, with guided: older mission guidance stops the tractor
odom_timeout: 0.2       # s, older measured odometry is not used
e_stop_timeout: 0.5     # s, e-stop heartbeat silence that stops and latches (0: none required)
guided: false           # true: a mission (block_mission) guides the tractor
max_travel_per_scan: 0.1  # m between scans at most: speed <= this x the driver's scan_rate
lateral_integral_distance: 10.0  # m of travel, integral action on the lateral error (0: off)
lateral_integral_limit: 0.1      # m, the integral's largest offset (it accumulates within it)
max_dt: 0.5             # s, longest cycle over which the speed is ramped
# The wheelbase, the steering limits, max_decel and the front overhang come
# from ~tractor_config (tractor.yaml, required) and nowhere else.
