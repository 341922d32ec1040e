# tests/worlds/block_omega.yaml's first two lanes with a post (0.2 m radius,
# person-sized) on the headland, on the omega turn's loop about 9 m beyond
# the row ends: the turn must stop short of it.
rows:
  - {start: [0.0, -4.5], end: [20.0, -4.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, -1.5], end: [20.0, -1.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, 1.5], end: [20.0, 1.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
block: {lanes: [0, 1], headland_m: 15.0}
obstacles:
  - {x: 29.0, y: -0.3, radius: 0.2}
clutter: {density_per_m2: 0.05, radius: 0.02}
start_pose: [-4.0, -3.0, 0.0]
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 13
