# A lane across a 3 deg slope (rising to the left), for the IMU's rostest:
# the tractor stands on it, rolled left side up.
rows:
  - start: [0.0, 1.5]
    end: [30.0, 1.5]
    tree_spacing: 1.0
    trunk_radius: 0.08
  - start: [0.0, -1.5]
    end: [30.0, -1.5]
    tree_spacing: 1.0
    trunk_radius: 0.08
terrain: {slope_deg: {along: 0.0, across: 3.0}}
start_pose: [2.0, 0.0, 0.0]
goal_along_lane: 25.0
seed: 1
