# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed-trial plots (matplotlib, Agg backend: no display needed)."""

import math
from typing import Any, Mapping, Sequence

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import RunRecord, along_at  # noqa: E402
from .world import Lane, Scene, WorldSpec  # noqa: E402


def plot_errors(records: Sequence[RunRecord], path: str) -> None:
    """The paper's Fig. 10 per speed: raw vs AR errors over distance.

    The paper's Fig. 10 per speed: raw vs AR lateral (m) and heading (deg)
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


def _draw_scene(ax: Any, scene: Scene) -> None:
    """The world's canopies, trunks, clutter and obstacles as circles (map m)."""
    for circles, colour, label in ((scene.canopies, "#b5d99c", "canopy"),
                                   (scene.trunks, "#6b4f2a", "trunk"),
                                   (scene.clutter, "#9bbf6a", "clutter"),
                                   (scene.obstacles, "tab:red", "obstacle")):
        for k, (x, y, r) in enumerate(circles):
            ax.add_patch(plt.Circle((x, y), max(r, 0.03), color=colour,
                                    label=label if k == 0 else None))


def _draw_paths(ax: Any, records: Sequence[RunRecord], title: str) -> None:
    """Each run's driven path of base_link (map m), one colour per run, on a map
    of equal axes with the legend outside on the right."""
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
    ax.set_title(title)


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
    _draw_scene(ax, scene)
    s = np.array([-5.0, goal + 5.0])
    centre = lane.origin[None, :] + s[:, None] * lane.u[None, :]
    ax.plot(centre[:, 0], centre[:, 1], color="0.5", lw=0.8, ls=":", label="lane centreline")
    g = lane.origin + goal * lane.u
    ax.plot([g[0] - 1.5 * lane.nrm[0], g[0] + 1.5 * lane.nrm[0]],
            [g[1] - 1.5 * lane.nrm[1], g[1] + 1.5 * lane.nrm[1]], color="tab:green",
            lw=1.5, label="goal")
    _draw_paths(ax, records, "driven paths of base_link")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_block_paths(world: WorldSpec, scene: Scene, records: Sequence[RunRecord],
                     path: str) -> None:
    """Driven paths of base_link over a whole block.

    Driven paths of base_link over a whole block (m): the trees, each
    lane's centreline, the row-end lines and the headland's edge.

    :param world: the block world.
    :param scene: the world's circles.
    :param records: the runs, one path each (truth_xy over the whole run).
    :param path: PNG file to write.
    """
    b = world.block
    ux, uy = b.direction
    along = [ux * p[0] + uy * p[1] for r in world.rows for p in (r.start, r.end)]
    across = [-uy * p[0] + ux * p[1] for r in world.rows for p in (r.start, r.end)]
    a_lo, a_hi = min(along), max(along)
    c_lo, c_hi = min(across), max(across)
    h = b.headland_m

    def to_map(a, c):
        a, c = np.asarray(a, dtype=float), np.asarray(c, dtype=float)
        return a * ux - c * uy, a * uy + c * ux

    span_a, span_c = a_hi - a_lo + 2 * h, c_hi - c_lo + 2 * h
    w = 12.0
    fig, ax = plt.subplots(figsize=(w, max(3.5, min(12.0, w * span_c / span_a)) + 0.6))
    _draw_scene(ax, scene)
    for k, i in enumerate(b.lanes):
        ln = b.lane(i)
        x, y = to_map([ln.start, ln.end], [ln.centre, ln.centre])
        ax.plot(x, y, color="0.5", lw=0.8, ls=":", label="lane centrelines" if k == 0 else None)
        # labelled outside the headland's near edge, clear of the paths
        at = to_map(a_lo - h - 0.3, ln.centre)
        ax.annotate("lane %d" % i, at, fontsize=7, ha="right", va="center", color="0.4")
        ax.update_datalim([to_map(a_lo - h - 4.0, ln.centre)])
    for k, a in enumerate((a_lo, a_hi)):
        x, y = to_map([a, a], [c_lo, c_hi])
        ax.plot(x, y, color="tab:green", lw=1.0, ls="--", label="row ends" if k == 0 else None)
    x, y = to_map([a_lo - h, a_hi + h, a_hi + h, a_lo - h, a_lo - h],
                  [c_lo - h, c_lo - h, c_hi + h, c_hi + h, c_lo - h])
    ax.plot(x, y, color="tab:orange", lw=1.0, label="headland edge (%.0f m)" % h)
    _draw_paths(ax, records, "driven paths of base_link over the block (lanes %s)"
                % ", ".join(str(i) for i in b.lanes))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_fpe(runs: Sequence[Mapping[str, Any]], path: str) -> None:
    """The paper's Fig. 9: FPE against the AR order k.

    The paper's Fig. 9: FPE against the AR order k, lateral and heading,
    one curve per speed (each normalised to its smallest value).

    :param runs: report.json run entries with their "fpe" curves.
    :param path: PNG file to write.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for r in runs:
        fp = r.get("fpe") or {}
        for ax, key in zip(axes, ("lateral_m2", "heading_deg2")):
            v = [x for x in fp.get(key, []) if x is not None]
            if len(v) == len(fp.get("k", [])) and v:
                ax.plot(fp["k"], np.array(v) / min(v), marker="o", ms=3,
                        label="%.2f m/s" % r["speed_mps"])
    for ax, title in zip(axes, ("lateral error", "heading error")):
        ax.set_xlabel("AR order k")
        ax.set_ylabel("FPE(k) / min FPE")
        ax.set_title("FPE, %s (sampled every 0.1 s)" % title, fontsize=9)
        ax.grid(True, lw=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_specified(records: Sequence[RunRecord], segment: Sequence[float], path: str) -> None:
    """The paper's Fig. 11: the AR errors over the specified run.

    The paper's Fig. 11: the AR lateral (m) and heading (deg) error over
    the specified run, per speed, with its maxima marked.

    :param records: the runs.
    :param segment: (a, b) of the specified run along the lane (m).
    :param path: PNG file to write.
    """
    fig, axes = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True)
    a, b = segment
    for rec in records:
        al = along_at(rec, rec.ar.t)
        m = (al >= a) & (al <= b)
        for ax, attr, scale in ((axes[0], "lateral", 1.0), (axes[1], "heading", 180 / math.pi)):
            y = getattr(rec.ar, attr)[m] * scale
            line, = ax.plot(al[m], y, lw=0.9, label="%.2f m/s" % rec.speed_mps)
            if len(y):
                i = int(np.argmax(np.abs(y)))
                ax.plot(al[m][i], y[i], "v", color=line.get_color(), ms=6)
    axes[0].set_ylabel("AR lateral error, m")
    axes[1].set_ylabel("AR heading error, deg")
    axes[1].set_xlabel("along-lane distance, m (the specified run)")
    for ax in axes:
        ax.grid(True, lw=0.3)
        ax.axhline(0.0, color="0.7", lw=0.5)
    axes[0].legend(fontsize=7, ncol=3)
    axes[0].set_title("Specified run, AR errors; triangles: the maxima", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_stationary(stationary: Mapping[str, Any], runs: Sequence[Mapping[str, Any]],
                    path: str) -> None:
    """The paper's Fig. 12: RMS errors parked vs moving.

    The paper's Fig. 12: RMS errors parked vs moving (raw and AR), lateral
    (m) and heading (deg).

    :param stationary: report.json "stationary".
    :param runs: report.json run entries (the moving runs, complete run).
    :param path: PNG file to write.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
    labels = ["parked"] + ["%.2f" % r["speed_mps"] for r in runs]
    for ax, key, unit in ((axes[0], "lateral_rms_m", "m"), (axes[1], "heading_rms_deg", "deg")):
        for j, (name, colour) in enumerate((("raw", "0.6"), ("ar", "k"))):
            vals = [stationary[name][key]] + [r["measured"]["complete"][name][key] for r in runs]
            vals = [np.nan if v is None else v for v in vals]
            ax.bar(np.arange(len(vals)) + (j - 0.5) * 0.38, vals, 0.38, color=colour,
                   label=name)
        ax.set_xticks(np.arange(len(labels)))
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_xlabel("speed, m/s")
        ax.set_ylabel("RMS, %s" % unit)
        ax.grid(True, axis="y", lw=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("Stationary vs moving: lateral error", fontsize=9)
    axes[1].set_title("Stationary vs moving: heading error", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
