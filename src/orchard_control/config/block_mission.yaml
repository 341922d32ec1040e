# block_mission parameters (private, ~name). SI units, angles in rad.
rate: 10.0                # Hz, cycle of the guidance
odom_frame: odom
base_frame: base_link
speed: 0.8                # m/s on the headland turns
turn_start: 0.5           # m past the row end a turn begins (row_controller's row_end_offset)
entry_length: 4.0         # m straight into the next lane on odometry after a turn
acquire_timeout: 5.0      # s standing at the end of the entry for the lane: lane_not_found
confirm_count: 3          # estimates in a row that confirm the next lane
max_lateral: 0.5          # m, lateral error of a confirming estimate
max_heading: 0.17453292519943295  # rad (10 deg), heading error of a confirming estimate
min_confidence: 0.3
max_disagreement: 0.75    # m, between its lateral error and odometry's prediction
anchor_range: 15.0        # m, row-end sightings nearer than this anchor a turn
anchor_count: 9           # newest sightings whose median anchors it
path_margin: 0.1          # m, footprint grown by this for the path obstacle check
obstacle_min_cells: 3     # 0.1 m grid cells a return must fill to count
obstacle_cluster_radius: 0.15  # m, a larger jump between consecutive returns splits clusters
obstacle_min_width: 0.12  # m, a cluster this wide is an obstacle (weeds are not)
obstacle_lookahead: 10.0  # m of remaining path checked
curvature_use: 0.9        # share of full lock the turns are planned with
margin: 0.3               # m kept from the headland's far edge and the row ends
# tractor_config and mission_file are required (no defaults).
