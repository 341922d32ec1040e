# worlds/default.yaml with the scanner not where the stack's calibration
# says: 5 cm further left and turned 1 deg more to the left on the antenna
# than orchard_bringup's calibration.yaml (x 2.57, y -0.056, yaw 2.8 deg). The
# simulator casts from true_mount; the stack keeps its calibration.yaml.
# The package README, "The cost of a mount error", measures what that costs
# and that a wall calibration (wall_survey, calibrate_lms --bag) removes it.
rows:
  - start: [0.0, 1.5]        # left row
    end: [48.0, 1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    canopy_radius: 0.15
    position_jitter: 0.03
    missing: [[14.5, 17.5], [32.5, 35.5]]
  - start: [0.0, -1.5]       # right row
    end: [48.0, -1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    canopy_radius: 0.15
    position_jitter: 0.03
    missing: [[23.5, 26.5]]
clutter: {density_per_m2: 0.05, radius: 0.02}  # weeds across the lane
start_pose: [-6.0, 0.3, 4.0]   # 6 m of approach before the first trees
goal_along_lane: 40.0
specified_segment: [4.0, 14.0]   # no gaps in either row
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 7
true_mount: {x: 2.57, y: -0.006, yaw_deg: 3.8}
