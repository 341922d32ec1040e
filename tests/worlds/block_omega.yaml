# Three adjacent lanes with a 15 m headland: deep enough for omega turns
# (the bulb turn into the next lane needs about 14 m for this tractor).
rows:
  - {start: [0.0, -4.5], end: [20.0, -4.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, -1.5], end: [20.0, -1.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, 1.5], end: [20.0, 1.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, 4.5], end: [20.0, 4.5], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
block: {lanes: [0, 1, 2], headland_m: 15.0}
clutter: {density_per_m2: 0.05, radius: 0.02}
start_pose: [-4.0, -3.0, 0.0]
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 12
