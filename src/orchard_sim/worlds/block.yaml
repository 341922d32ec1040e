# A block of four lanes (five rows 3 m apart, 24 m long, young trees 1 m
# apart, one gap) with 8 m of free headland beyond the row ends at both
# ends: the tractor drives lane 0 along +x, turns into lane 1, and so on.
# Adjacent lanes are closer than two turning radii (2 x 3.0 m) and an
# omega turn for this tractor's 3.2 m front needs about 14 m of headland,
# so the turns here are K-turns (forward, reverse, forward).
rows:
  - {start: [0.0, -6.0], end: [24.0, -6.0], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, -3.0], end: [24.0, -3.0], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03, missing: [[9.5, 11.5]]}
  - {start: [0.0, 0.0], end: [24.0, 0.0], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, 3.0], end: [24.0, 3.0], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
  - {start: [0.0, 6.0], end: [24.0, 6.0], tree_spacing: 1.0, trunk_radius: 0.09,
     canopy_radius: 0.15, position_jitter: 0.03}
block: {lanes: [0, 1, 2, 3], headland_m: 8.0}
clutter: {density_per_m2: 0.05, radius: 0.02}   # weeds in every lane
start_pose: [-4.0, -4.5, 0.0]   # in front of lane 0, facing along it
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 11
