# sick_lms_driver/LmsDriverNodelet (REP 138 names). ~serial_port and ~serial_baud
# come from the launch arguments (tractor.launch port:= baud:=).
frame_id: laser        # frame of the published LaserScan
angle: 180             # deg, field of view: 100 | 180
resolution: 1.0        # deg, angular step: 1.0 | 0.5 | 0.25
units: cm              # cm (80 m range mode) | mm (8 m range mode)
time_offset: 0.0       # s, subtracted from the first byte's arrival time
