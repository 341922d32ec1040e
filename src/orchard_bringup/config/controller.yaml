# orchard_control row_controller. The speed comes from the launch argument
# (sim.launch speed:=, tractor.launch speed:=); wheelbase, steering limits,
# braking and the front overhang from tractor.yaml (~tractor_config).
rate: 10.0             # Hz, steering command rate
max_age: 0.3           # s, an estimate older than this stops the tractor
gap_distance: 3.0      # m, blind travel allowed through a gap in the rows
stop_margin: 1.0       # m, clearance left before an obstacle in the lane
max_accel: 0.5         # m/s^2, acceleration limit
lookahead_min: 2.5     # m, shortest pure-pursuit look-ahead
lookahead_gain: 1.0    # s, look-ahead added per m/s of speed
