# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# lms_driver (node lms_driver_node, nodelet sick_lms_driver/LmsDriverNodelet):
# the defaults of every private parameter (~name), as LmsDriverParams states them
# (test_defaults checks it). Launch files load this first, then the tractor's own
# values. The deprecated ~port and ~baud are read only where ~serial_port and
# ~serial_baud are unset, so with this file loaded they are ignored (with a warning).
serial_port: /dev/ttyUSB0  # serial device
serial_baud: 38400         # Bd, desired line rate: 9600 | 19200 | 38400 | 500000
frame_id: laser            # header.frame_id of scan
time_offset: 0.0           # s, subtracted from the first byte's arrival time, within (-1, 1)
line_clock: wall           # wall (a real LMS) | ros (the emulator on sim time)
angle: 180                 # deg, scanning angle: 100 | 180
resolution: 1.0            # deg, angular resolution: 1.0 | 0.5 | 0.25
units: cm                  # cm (80 m range mode) | mm (8 m range mode)
address: 0                 # unit address 0..127
diagnostic_tolerance: 0.25  # fraction below the expected scan rate still reported OK
baud_attempts: 3           # failed switches to serial_baud before the next lower rate
