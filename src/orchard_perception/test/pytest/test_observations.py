# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The observation data and its CSV file (orchard_perception.calibration.observations)."""
import dataclasses

import pytest

from calib_synth import noisy_observations
from orchard_perception.calibration.observations import (CSV_COLUMNS, MIN_OBSERVATIONS,
                                                         Observation, ObservationFileError,
                                                         read_observations_csv,
                                                         write_observations_csv)

#: The column order of the README's table and of every CSV written so far.
DOCUMENTED_COLUMNS = ("antenna_e", "antenna_n", "vehicle_yaw_deg", "wall_e0", "wall_n0",
                      "wall_e1", "wall_n1", "laser_wall_distance", "laser_wall_angle_deg")


def rows(count=4):
    """count observation rows as CSV text cells, in CSV_COLUMNS order."""
    return [["%.6f" % getattr(o, c) for c in CSV_COLUMNS]
            for o in noisy_observations(count=count, seed=1)]


def write(path, lines):
    path.write_text("".join(line + "\n" for line in lines))
    return str(path)


def test_columns_are_the_dataclass_fields_in_the_documented_order():
    assert CSV_COLUMNS == DOCUMENTED_COLUMNS
    assert tuple(f.name for f in dataclasses.fields(Observation)) == CSV_COLUMNS


def test_written_file_reads_back(tmp_path):
    obs = noisy_observations(count=7, seed=4)
    path = str(tmp_path / "obs.csv")
    write_observations_csv(path, obs)
    back = read_observations_csv(path)
    assert len(back) == 7
    for a, b in zip(obs, back):
        assert dataclasses.astuple(b) == pytest.approx(dataclasses.astuple(a), abs=1e-6)
    assert (tmp_path / "obs.csv").read_text().splitlines()[0] == ",".join(CSV_COLUMNS)


def test_columns_in_any_order_and_blank_lines(tmp_path):
    order = list(reversed(CSV_COLUMNS))
    lines = [" , ".join(order), ""]
    for r in rows(3):
        lines += [",".join(reversed(r)), "  ,  "]
    back = read_observations_csv(write(tmp_path / "obs.csv", lines))
    want = [dict(zip(CSV_COLUMNS, map(float, r))) for r in rows(3)]
    assert [dataclasses.asdict(o) for o in back] == want


@pytest.mark.parametrize("cell, problem", [("abc", "'abc' is not a number"),
                                           ("inf", "'inf' is not finite"),
                                           ("", "'' is not a number")])
def test_bad_cell_names_file_line_and_column(tmp_path, cell, problem):
    body = rows(4)
    body[2][CSV_COLUMNS.index("vehicle_yaw_deg")] = cell
    # A blank line before the data still counts: the bad row is line 5.
    path = write(tmp_path / "obs.csv", [",".join(CSV_COLUMNS), ""] + [",".join(r) for r in body])
    with pytest.raises(ObservationFileError) as err:
        read_observations_csv(path)
    assert str(err.value) == "%s line 5: column vehicle_yaw_deg: %s" % (path, problem)


def test_header_defects_name_the_header_line(tmp_path):
    header = ",".join(CSV_COLUMNS)
    cases = [
        ([header.replace("wall_n1", "wall_n2")], "missing column(s) wall_n1"),
        ([header + ",comment"], "unknown column(s) comment"),
    ]
    for lines, message in cases:
        path = write(tmp_path / "h.csv", ["", ""] + lines + [",".join(r) for r in rows(3)])
        with pytest.raises(ObservationFileError) as err:
            read_observations_csv(path)
        assert str(err.value) == "%s line 3: %s" % (path, message)


def test_repeated_column_is_refused(tmp_path):
    path = write(tmp_path / "r.csv", [",".join(CSV_COLUMNS + ("antenna_e",))]
                 + [",".join(r + [r[0]]) for r in rows(3)])
    with pytest.raises(ObservationFileError, match="line 1: repeated column name"):
        read_observations_csv(path)


def test_too_few_rows(tmp_path):
    path = write(tmp_path / "few.csv", [",".join(CSV_COLUMNS)]
                 + [",".join(r) for r in rows(MIN_OBSERVATIONS - 1)])
    with pytest.raises(ObservationFileError) as err:
        read_observations_csv(path)
    assert str(err.value) == "%s: %d observation row(s), at least %d are needed" % (
        path, MIN_OBSERVATIONS - 1, MIN_OBSERVATIONS)


def test_unreadable_file_names_it(tmp_path):
    missing = str(tmp_path / "none.csv")
    with pytest.raises(ObservationFileError, match="cannot read %s" % missing):
        read_observations_csv(missing)
    binary = tmp_path / "bin.csv"
    binary.write_bytes(b"\xff\xfe\x00\x81" * 50)
    with pytest.raises(ObservationFileError) as err:
        read_observations_csv(str(binary))
    assert str(binary) in str(err.value)
