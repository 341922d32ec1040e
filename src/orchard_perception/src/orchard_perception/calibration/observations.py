# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Wall observations: the data the calibration solves from, and its CSV file.

Standard library only. One :class:`Observation` is one row of the observation
CSV; the columns are the dataclass's fields, in its order (:data:`CSV_COLUMNS`).
The geometry behind the columns is in :mod:`orchard_perception.calibration.solver`.
"""

import csv
import math
from dataclasses import dataclass, fields
from typing import List, Sequence

#: Fewest observations that can determine (a, b, delta) with a residual.
MIN_OBSERVATIONS = 3


class ObservationFileError(ValueError):
    """Observations cannot be read: the message names the file (and line, column)."""


@dataclass
class Observation:
    """One wall observation: where the vehicle stood and what the scanner saw.

    Positions in UTM metres, angles in degrees counter-clockwise (CCW) from UTM
    east, except ``laser_wall_angle_deg``, which is measured in the scanner frame.
    """

    antenna_e: float  #: m, RTK-GPS antenna easting
    antenna_n: float  #: m, antenna northing
    vehicle_yaw_deg: float  #: deg, direction of the vehicle's forward axis, CCW from east
    wall_e0: float  #: m, first surveyed wall point, easting
    wall_n0: float  #: m, first surveyed wall point, northing
    wall_e1: float  #: m, second surveyed wall point, easting
    wall_n1: float  #: m, second surveyed wall point, northing
    laser_wall_distance: float  #: m, perpendicular distance from the scanner to the wall line
    #: deg, direction of the wall line in the scanner frame, CCW from its x axis, [0, 180)
    laser_wall_angle_deg: float


#: CSV columns of an observation file, in the order the writer uses.
CSV_COLUMNS = tuple(f.name for f in fields(Observation))


def read_observations_csv(path: str) -> List[Observation]:
    """Read an observation CSV: a header row with exactly :data:`CSV_COLUMNS` (any order).

    Blank lines are skipped; line numbers in messages count every line of the file.

    :param path: file path
    :returns: the observations, in file order (at least :data:`MIN_OBSERVATIONS`)
    :raises ObservationFileError: naming the file, and the line and column where
        there is one, on any defect (unreadable, missing or unknown column, a cell
        that is not a finite number, a row of the wrong length, too few rows)
    """
    try:
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
    except (OSError, UnicodeDecodeError) as err:
        raise ObservationFileError("cannot read %s: %s" % (path, err)) from err
    except csv.Error as err:
        raise ObservationFileError("%s: not a CSV file: %s" % (path, err)) from err
    numbered = [(k + 1, r) for k, r in enumerate(rows) if any(c.strip() for c in r)]
    if not numbered:
        raise ObservationFileError("%s: empty file, expected a header row" % path)
    header_line, header = numbered[0]
    names = [h.strip() for h in header]
    missing = [c for c in CSV_COLUMNS if c not in names]
    if missing:
        raise ObservationFileError(
            "%s line %d: missing column(s) %s" % (path, header_line, ", ".join(missing)))
    unknown = [h for h in names if h not in CSV_COLUMNS]
    if unknown:
        raise ObservationFileError(
            "%s line %d: unknown column(s) %s" % (path, header_line, ", ".join(unknown)))
    if len(set(names)) != len(names):
        raise ObservationFileError("%s line %d: repeated column name" % (path, header_line))
    observations = []
    for line, row in numbered[1:]:
        if len(row) != len(names):
            raise ObservationFileError(
                "%s line %d: %d cells, the header has %d" % (path, line, len(row), len(names)))
        values = {}
        for name, cell in zip(names, row):
            try:
                value = float(cell)
            except ValueError:
                raise ObservationFileError(
                    "%s line %d: column %s: %r is not a number"
                    % (path, line, name, cell.strip())) from None
            if not math.isfinite(value):
                raise ObservationFileError(
                    "%s line %d: column %s: %r is not finite" % (path, line, name, cell.strip()))
            values[name] = value
        observations.append(Observation(**values))
    if len(observations) < MIN_OBSERVATIONS:
        raise ObservationFileError(
            "%s: %d observation row(s), at least %d are needed"
            % (path, len(observations), MIN_OBSERVATIONS))
    return observations


def write_observations_csv(path: str, observations: Sequence[Observation]) -> None:
    """Write observations as a CSV that :func:`read_observations_csv` reads back.

    Every value is written with six decimals (1 um, 1e-6 deg).

    :param path: file path (created or replaced)
    :param observations: the rows, in order
    :raises OSError: if the file cannot be written
    """
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_COLUMNS)
        for ob in observations:
            writer.writerow(["%.6f" % getattr(ob, c) for c in CSV_COLUMNS])
