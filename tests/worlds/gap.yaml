# A 3 m gap in the left row: the detector must bridge it with the right row
# and the learned row width, and the tractor must go on.
rows:
  - start: [0.0, 1.5]
    end: [36.0, 1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    position_jitter: 0.02
    missing: [[13.5, 16.5]]
  - start: [0.0, -1.5]
    end: [36.0, -1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    position_jitter: 0.02
start_pose: [-3.0, 0.0, 0.0]
goal_along_lane: 28.0
specified_segment: [3.0, 12.0]
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 11
