# The default orchard family: every kind of lane the stack must drive.
# [lo, hi]: drawn uniformly; {choices: [...]}: one of them; a bare number:
# that value. See the package README, "Procedural orchards".
lane_width_m: [2.4, 5.0]          # between the two row lines
row_length_m: [24.0, 40.0]        # first to last nominal trunk
tree_spacing_m: [0.5, 3.0]
swath:                            # the footprint the lanes are drawn for (orchard_bringup's tractor)
  front_m: 3.2                    # base_link to the front bumper
  rear_m: 0.6
  half_width_m: 0.8
  margin_m: 0.15                  # the start pose keeps the footprint this far off the trees (crowns, else trunks)
trunk_radius_m: [0.03, 0.20]
canopy:
  radius_m: [0.0, 1.0]            # a second circle around each trunk at scan height
  none_prob: 0.3                  # share of lanes of young trees without canopies
  hedgerow_prob: 0.25             # share of canopied lanes whose crowns touch
  swath_clearance_m: 0.2          # canopies stay this far off the tractor's centred swath (for 2 sigma of jitter)
position_jitter_m: [0.0, 0.1]     # std dev of each trunk's offset
missing_tree_prob: [0.0, 0.05]    # per tree: single missing trees
gaps:
  count: [0, 2]                   # per row
  length_m: [1.0, 5.0]
  both_sides_prob: 0.3            # a gap faced by one in the other row
  both_sides_max_m: 2.5           # facing gaps overlap less than gap_distance (3 m)
weeds:
  density_per_m2: [0.0, 0.2]
  radius_m: [0.01, 0.05]          # each weed's radius drawn in this range
heading_deg: [-180.0, 180.0]      # rows at any angle to the map axes
rows_end_at_goal_prob: 0.5        # else the rows go on past the goal by:
rows_beyond_goal_m: [5.0, 10.0]
start:
  before_trees_m: [0.0, 3.0]      # base_link before the first trees
  lateral_m: [-0.4, 0.4]          # off the centreline (less where the swath needs it)
  yaw_deg: [-8.0, 8.0]            # off the row direction
scanner:
  resolution_deg: {choices: [1.0, 0.5, 0.25]}
  noise_std_m: [0.01, 0.04]
obstacles:
  prob: 0.0                       # make_world --obstacle places one in every lane
  kinds: {choices: [person, post, bin]}
  along_m: [10.0, 25.0]           # along the lane (before the goal)
  lateral_m: [-0.3, 0.3]          # off the centreline
