# orchard_perception/RowDetectorNodelet.
reference_frame: base_link   # frame the row lines and errors are expressed in
method: grid_hough           # grid_hough | polar_hough
expected_row_width: 3.0      # m, lane width between the two tree rows
max_lines: 8                 # Hough lines kept after suppression (package default 16):
                             # fewer candidates, the rows of this lane are never weaker
