# The paper-like test lane (Barawid et al. 2007, sec. 4.1): a 40 m x 3 m lane
# between two rows of young trees, with gaps where trees are missing. The rows
# go on 8 m past the goal so the row-end stop never fights the goal.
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
