#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Draws doc/row_detection.png: how one scan becomes two row lines.

Runs the detector's benchmark executable in its --dump mode (a synthetic
orchard scan: 0.5 deg beams, 2.5 cm noise, jitter, gaps, canopies, weeds),
then plots the returns, the occupied grid cells, the Hough candidates, the
refined row lines and the lane centreline in base_link.

Usage (after building and sourcing devel/setup.bash):
    /usr/bin/python3 doc/make_figure.py [--bench PATH] [--out doc/row_detection.png]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def line_points(angle, offset, t0, t1):
    dx, dy = math.cos(angle), math.sin(angle)
    fx, fy = -dy * offset, dx * offset
    return [fx + t0 * dx, fx + t1 * dx], [fy + t0 * dy, fy + t1 * dy]


def find_bench():
    try:
        out = subprocess.check_output(
            ["catkin_find", "--first-only", "orchard_perception", "bench_row_detector"], text=True)
        return out.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default=None,
                    help="path of bench_row_detector (default: catkin_find)")
    ap.add_argument("--out", default=os.path.join(here, "row_detection.png"))
    args = ap.parse_args()
    bench = args.bench or find_bench()
    if not bench:
        sys.exit("bench_row_detector not found: build and source devel/setup.bash, or pass --bench")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.check_call([bench, "--dump", tmp])
        points = read_csv(os.path.join(tmp, "points.csv"))
        cells = read_csv(os.path.join(tmp, "cells.csv"))
        lines = read_csv(os.path.join(tmp, "lines.csv"))

    fig, ax = plt.subplots(figsize=(10, 5.2), dpi=100)
    cell = 0.1
    for c in cells:
        ax.add_patch(Rectangle((float(c["x"]) - cell / 2, float(c["y"]) - cell / 2), cell, cell,
                               color="#f4b183", lw=0, zorder=1))
    ax.scatter([float(p["x"]) for p in points], [float(p["y"]) for p in points], s=4, c="k",
               zorder=3,
               label="scan returns (base_link)")
    ax.add_patch(Rectangle((0.0, -5.0), 12.0, 10.0, fill=False, ls=":", ec="#999999", zorder=0))
    ax.plot([], [], "s", color="#f4b183", label="occupied 0.1 m grid cells (Hough input)")
    first = True
    for row in lines:
        kind = row["kind"]
        if kind == "laser":
            ax.plot(float(row["angle"]), float(row["offset"]), "^", color="tab:purple", ms=10,
                    zorder=5,
                    label="laser")
            continue
        a, o = float(row["angle"]), float(row["offset"])
        xs, ys = line_points(a, o, 0.0, 12.0)
        if kind == "candidate":
            ax.plot(xs, ys, color="#9dc3e6", lw=0.8, zorder=2,
                    label="Hough candidates" if first else None)
            first = False
        elif kind in ("left", "right"):
            ax.plot(xs, ys, color="tab:blue", lw=2.2, zorder=4,
                    label="row lines (robust least squares)" if kind == "left" else None)
        elif kind == "centre":
            ax.plot(xs, ys, color="tab:green", lw=2.2, zorder=4, label="centreline (target course)")
        elif kind == "truth":
            ax.plot(xs, ys, color="tab:red", lw=1.2, ls="--", zorder=4, label="true centreline")
    ax.plot([0.0], [0.0], "o", color="tab:green", ms=7, zorder=6)
    ax.annotate("base_link: lateral_error = (r_L - r_R)/2\nheading_error = row direction",
                xy=(0.0, 0.0), xytext=(0.3, -3.6), fontsize=9,
                arrowprops=dict(arrowstyle="->", color="0.3"))
    ax.set_xlim(-1.0, 12.5)
    ax.set_ylim(-4.2, 4.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x forward (m)")
    ax.set_ylabel("y left (m)")
    ax.set_title("One scan -> grid -> Hough lines (heading range +-20 deg) -> left/right rows"
                 " -> centreline")
    ax.legend(loc="lower right", fontsize=8, ncol=2, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(args.out)
    print(args.out)


if __name__ == "__main__":
    main()
