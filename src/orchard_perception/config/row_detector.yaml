# Row detector (orchard_perception/RowDetectorNodelet, row_detector_node) parameters.
# Units: m, rad, Hz. See README.md "Node API" for every parameter.
reference_frame: base_link    # frame of the estimate; the laser mount comes from tf (static)
method: grid_hough            # grid_hough (cv::HoughLines on the grid) | polar_hough (paper eq. 3)

# Region searched, in reference_frame, and the grid cell
cell_size: 0.1                # m
grid_x_min: 0.0               # m
grid_x_max: 12.0              # m
grid_half_width: 5.0          # m, the grid spans y in [-half_width, +half_width]

# Hough
max_heading_error: 0.35       # rad, lines searched within +-this of the travel direction
theta_resolution: 0.008727    # rad (0.5 deg)
hough_threshold: 4            # votes
rho_resolution: 0.0           # m, Hough distance step; 0: one cell
nms_offset: 0.4               # m, weaker peaks this close in offset ...
nms_angle: 0.15               # rad, ... and angle to a stronger one are suppressed
max_lines: 16                 # lines kept after suppression

# Least-squares refinement over the inliers of each row
refine_initial_gate: 0.3      # m
refine_min_gate: 0.03         # m
refine_gate_sigmas: 4.0       # robust sigmas (1.4826 MAD)
refine_iterations: 4
surface_offset: 0.0           # m, move returns this far along the beam before fitting (0: off)

# Row pair choice and the learned row width
expected_row_width: 3.0       # m, prior for one-row inference; 0: unknown until both rows are seen
min_row_width: 1.5            # m
max_row_width: 8.0            # m
row_width_tolerance: 0.5      # m
row_width_alpha: 0.1          # exponential-average weight of a new pair
relearn_after: 20             # scans of rejected pairs before the width is learned afresh
max_parallel_error: 0.1       # rad
min_row_distance: 0.3         # m
single_row_min_votes: 8
single_row_min_support: 4     # support_bin stretches along a row holding a return (alone or in a pair) ...
support_bin: 0.5              # m
row_min_extent: 2.5           # m, ... or 3 of them spread at least this far
confidence_votes: 25.0        # votes of a fully supported row

# End of row and obstacles
end_of_row_margin: 1.5        # m
corridor_margin: 0.3          # m
corridor_margin_rms: 4.0      # row-line RMS residuals the corridor also stays inside each row line
obstacle_min_points: 2        # returns an obstacle cluster needs at least
obstacle_cluster_radius: 0.15 # m, a larger range jump between consecutive corridor returns splits clusters
obstacle_min_width: 0.12      # m, a corridor cluster this wide across the beams is an obstacle (weeds are not)
unknown_min_depth: 0.5        # m, unreadable beams (NaN, -Inf, < range_min) whose rays run this far along the corridor hide it

# Temporal consistency with the previous accepted estimate (scan stamps)
consistency_offset: 0.25      # m, allowed centreline offset change ...
consistency_angle: 0.07       # rad, ... and heading change between scans
consistency_offset_rate: 0.5  # m/s, allowed changes grow with the reference's age
consistency_angle_rate: 0.5   # rad/s
consistency_max_age: 0.5      # s, an older reference is not used
consistency_min_confidence: 0.25  # a less confident reference is not used
consistency_reject_limit: 3   # inconsistent scans in a row (invalid) before the new geometry is accepted; 0: off

# Ground projection: each scan onto the ground plane with the chassis' roll
# and pitch from imu/data (and a tilted mount's own tilt); ground returns out
use_imu: true                 # subscribe imu/data; false: scans taken as level
imu_timeout: 0.1              # s, a reading farther than this from the scan's stamp is not used
ground_clearance: 0.25        # m, a return lower than this above the ground plane is the ground ...
ground_angle_tolerance: 0.01  # rad, ... plus its range times this (the attitude's error)
ground_min_range: 5.0         # m, nearer ground returns are kept (seen as without the projection)
ground_time_constant: 4.0     # s, the ground plane: the attitude low-passed over this

# Wrapper
tf_recheck_period: 5.0        # s
marker_lifetime: 0.3          # s
marker_length: 10.0           # m, drawn length of lines whose rows run on
min_rate: 5.0                 # Hz, diagnostics: expected estimate rate range
max_rate: 100.0               # Hz
