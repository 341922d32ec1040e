# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# lms2xx_emulator --ros: the defaults of every private parameter (~name), as
# EmulatorOptions states them (the command line's defaults; test_defaults checks
# it). Loaded first by the launch files that start it; with it loaded, its values
# win over command-line flags. ~link is required (no default).
baud: 9600                  # Bd, the rate the emulated unit starts at after power-on
type: "LMS291;S05;V02.10 "  # type string of 3Ah (BAh) and 90h (trailing space as the unit sends it)
corrupt_every: 0            # corrupt the CRC of every Nth B0h telegram; 0: off
garbage_every: 0            # garbage burst before every Nth B0h telegram; 0: off
drop_bytes: 0.0             # probability of dropping each sent byte
status_flags: 0             # bits (of 0xC7) ORed into every status byte
refuse_baud: 0              # Bd, a switch to it is answered "not possible"; 0: off
wall_clock: false           # true: stay on the steady clock on sim time
