# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Property test of the observation CSV reader: any file either reads or
raises ObservationFileError naming the file (and the line and column where
there is one); no other exception leaks out."""
import math
import os

from hypothesis import HealthCheck, given, settings, strategies as st

from orchard_perception.calibration.observations import (CSV_COLUMNS, ObservationFileError,
                                                         read_observations_csv)

SETTINGS = settings(max_examples=200, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])

cell = (st.floats(allow_nan=True, allow_infinity=True).map(repr)
        | st.integers(-10 ** 400, 10 ** 400).map(str) | st.floats(-50, 50).map(str)
        | st.text(max_size=5) | st.sampled_from(["", " ", "1e999", "nan", "0x10", "\x00", '"']))
header = st.permutations(CSV_COLUMNS).map(list) | st.lists(
    st.sampled_from(CSV_COLUMNS + ("extra", "")), max_size=10)


@st.composite
def csv_text(draw):
    names = draw(header)
    n_rows = draw(st.integers(0, 6))
    lines = [",".join(names)]
    for _ in range(n_rows):
        width = draw(st.sampled_from([len(names), len(names), max(0, len(names) - 1),
                                      len(names) + 1]))
        lines.append(",".join(draw(cell) for _ in range(width)))
    return draw(st.sampled_from(["\n", "\r\n"])).join(lines)


@SETTINGS
@given(csv_text() | st.text(max_size=100) | st.binary(max_size=100))
def test_any_csv_reads_or_names_the_file(tmp_path, content):
    path = os.path.join(str(tmp_path), "obs.csv")
    data = content if isinstance(content, bytes) else content.encode("utf-8", "surrogatepass")
    with open(path, "wb") as f:
        f.write(data)
    try:
        obs = read_observations_csv(path)
    except ObservationFileError as e:
        msg = str(e)
        assert path in msg, msg
        if " column " in msg:  # a cell: its column is one of the header's
            assert msg.split(" column ", 1)[1].split(":", 1)[0] in CSV_COLUMNS, msg
    else:
        assert obs and all(math.isfinite(getattr(o, c)) for o in obs for c in CSV_COLUMNS)
