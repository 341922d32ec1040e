# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Scanner mounting calibration against a surveyed wall (Barawid et al. 2007, eqs. 5-16).

One module per job; each imports only those before it in this list:

* :mod:`.observations`: the :class:`Observation` data and its CSV file (standard
  library only);
* :mod:`.solver`: the mount from the observations (numpy only, no ROS);
* :mod:`.bag`: observations from a recording (rosbag and catkin, imported only
  when a bag is read);
* :mod:`.cli`: the ``calibrate_lms`` command (arguments, the calibration YAML,
  the residual plot, exit status).

The public names of all four are re-exported here, so that
``from orchard_perception.calibration import solve, Observation`` works; importing
the package loads no ROS module.
"""

from .observations import (CSV_COLUMNS, MIN_OBSERVATIONS, Observation, ObservationFileError,
                           read_observations_csv, write_observations_csv)
from .solver import (DEFAULT_MAX_CONDITION, DEFAULT_REJECT_SIGMA, MIN_ANGLE_SCALE_DEG,
                     MIN_ANTENNA_WALL_DISTANCE_M, MIN_DISTANCE_SCALE_M, MIN_WALL_LENGTH_M,
                     CalibrationError, CalibrationResult, Rejection, observation_terms,
                     simulate_observation, solve, wrap_half_turn, wrap_pi)
from .bag import observations_from_bag
from .cli import (DEFAULT_Z_M, EXIT_BAD_INPUT, EXIT_OK, EXIT_UNDETERMINED, build_arg_parser,
                  format_result_yaml, main, plot_residuals)

__all__ = [
    "CSV_COLUMNS", "MIN_OBSERVATIONS", "Observation", "ObservationFileError",
    "read_observations_csv", "write_observations_csv",
    "DEFAULT_MAX_CONDITION", "DEFAULT_REJECT_SIGMA", "MIN_ANGLE_SCALE_DEG",
    "MIN_ANTENNA_WALL_DISTANCE_M", "MIN_DISTANCE_SCALE_M", "MIN_WALL_LENGTH_M",
    "CalibrationError", "CalibrationResult", "Rejection", "observation_terms",
    "simulate_observation", "solve", "wrap_half_turn", "wrap_pi",
    "observations_from_bag",
    "DEFAULT_Z_M", "EXIT_BAD_INPUT", "EXIT_OK", "EXIT_UNDETERMINED", "build_arg_parser",
    "format_result_yaml", "main", "plot_residuals",
]
