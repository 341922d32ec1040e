# A single straight wall (densely packed 3 cm posts, 5 cm apart) along x at
# y = 3 m, for the scanner mounting calibration: the tractor stands at the
# origin facing along the wall; turning it changes psi. With one row there is
# no lane: the ground truth is taken relative to the wall line.
rows:
  - start: [-10.0, 3.0]
    end: [20.0, 3.0]
    tree_spacing: 0.05
    trunk_radius: 0.03
start_pose: [0.0, 0.0, 0.0]
goal_along_lane: 1000.0
scanner: {noise_std: 0.01, resolution_deg: 1.0, range_mode: 80m}
seed: 3
