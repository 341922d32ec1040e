# One headland turn as driven (orchard_msgs/DriveBlock result).
int32 from_lane
int32 to_lane
# u_turn | omega | k_turn
string kind
# s, the plan's duration at the commanded speed (cusps included).
float64 planned_s
# s, from leaving the row end to the end of the turn's path.
float64 duration_s
# s, from leaving the row end to following the next lane.
float64 handover_s
# m, the plan's deepest footprint point beyond the row ends.
float64 planned_excursion_m
