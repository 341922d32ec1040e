# orchard_control row_controller. The speed comes from the launch argument
# (sim.launch speed:=, tractor.launch speed:=); wheelbase and steering limits
# from tractor.yaml.
rate: 10.0          # Hz, steering command rate
max_age: 0.3        # s, an estimate older than this stops the tractor
gap_distance: 3.0   # m, distance driven through a gap in a row on one row
