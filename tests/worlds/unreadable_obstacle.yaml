# A person in a retro-reflective vest (or a black bin) steps into the middle
# of the lane at 15 m while the tractor drives (sim time 8 s): the scanner
# cannot range it (its beams read NaN, as the LMS reports dazzle or no
# signal), so the corridor is unknown and the tractor must stop. The goal
# lies beyond it, so a run that does not stop ends in a collision.
rows:
  - start: [0.0, 1.5]
    end: [36.0, 1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    position_jitter: 0.02
  - start: [0.0, -1.5]
    end: [36.0, -1.5]
    tree_spacing: 1.0
    trunk_radius: 0.09
    position_jitter: 0.02
obstacles: [{x: 15.0, y: 0.0, radius: 0.3, appear_at_s: 8.0, surface: unreadable}]
start_pose: [-3.0, 0.0, 0.0]
goal_along_lane: 28.0
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m}
seed: 13
