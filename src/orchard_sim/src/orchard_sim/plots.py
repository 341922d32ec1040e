# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed-trial plots (matplotlib, Agg backend: no display needed)."""

import math
from typing import Sequence

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import RunRecord, along_at  # noqa: E402
from .world import Lane, Scene  # noqa: E402


def plot_errors(records: Sequence[RunRecord], path: str) -> None:
    """The paper's Fig. 10 per speed: raw vs AR lateral (m) and heading (deg)
    error over along-lane distance (m), with the simulator's ground truth.

    :param records: the runs, one row of plots each.
    :param path: PNG file to write.
    """
    n = max(1, len(records))
    fig, axes = plt.subplots(n, 2, figsize=(12, 2.2 * n + 0.8), sharex=True, squeeze=False)
    for i, rec in enumerate(records):
        for j, (attr, scale, unit) in enumerate((("lateral", 1.0, "m"),
                                                 ("heading", 180.0 / math.pi, "deg"))):
            ax = axes[i][j]
            ax.plot(along_at(rec, rec.raw.t), getattr(rec.raw, attr) * scale,
                    color="0.65", lw=0.8, label="raw (row_estimate)")
            ax.plot(along_at(rec, rec.ar.t), getattr(rec.ar, attr) * scale,
                    color="k", lw=1.0, label="AR (row_estimate_filtered)")
            ax.plot(rec.truth_along, getattr(rec.truth, attr) * scale,
                    color="tab:blue", lw=1.0, ls="--", label="ground truth")
            ax.axhline(0.0, color="0.8", lw=0.5)
            ax.set_ylabel("%s error, %s" % (attr, unit))
            ax.set_title("%.2f m/s, %s error" % (rec.speed_mps, attr), fontsize=9)
            ax.grid(True, lw=0.3)
    axes[0][0].legend(fontsize=7, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("along-lane distance, m")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_paths(scene: Scene, lane: Lane, records: Sequence[RunRecord], goal: float,
               path: str) -> None:
    """Driven paths of base_link over the orchard map (m).

    :param scene: the world's circles.
    :param lane: the world's lane frame.
    :param records: the runs, one path each.
    :param goal: goal_along_lane (m).
    :param path: PNG file to write.
    """
    fig, ax = plt.subplots(figsize=(14, 3.8))
    for circles, colour, label in ((scene.canopies, "#b5d99c", "canopy"),
                                   (scene.trunks, "#6b4f2a", "trunk"),
                                   (scene.clutter, "#9bbf6a", "clutter"),
                                   (scene.obstacles, "tab:red", "obstacle")):
        for k, (x, y, r) in enumerate(circles):
            ax.add_patch(plt.Circle((x, y), max(r, 0.03), color=colour,
                                    label=label if k == 0 else None))
    s = np.array([-5.0, goal + 5.0])
    centre = lane.origin[None, :] + s[:, None] * lane.u[None, :]
    ax.plot(centre[:, 0], centre[:, 1], color="0.5", lw=0.8, ls=":", label="lane centreline")
    g = lane.origin + goal * lane.u
    ax.plot([g[0] - 1.5 * lane.nrm[0], g[0] + 1.5 * lane.nrm[0]],
            [g[1] - 1.5 * lane.nrm[1], g[1] + 1.5 * lane.nrm[1]], color="tab:green",
            lw=1.5, label="goal")
    cmap = plt.get_cmap("viridis")
    for i, rec in enumerate(records):
        if len(rec.truth_xy):
            ax.plot(rec.truth_xy[:, 0], rec.truth_xy[:, 1], lw=1.0,
                    color=cmap(i / max(1, len(records) - 1)),
                    label="%.2f m/s%s" % (rec.speed_mps, "" if rec.completed else " (failed)"))
    ax.set_aspect("equal")
    ax.set_xlabel("map x, m")
    ax.set_ylabel("map y, m")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.autoscale_view()
    ax.set_title("driven paths of base_link")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
