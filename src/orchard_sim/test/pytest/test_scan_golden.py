# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Worlds without the field keys keep their scans, to a micrometre, by seed.

The fingerprints in test/data/scan_digests.json were recorded from the simulator
before terrain, heights, the 3D ray-cast, the sensor model and the tractor's
actuator and suspension models were added: every world that uses none of
them (worlds/default.yaml, the drawn worlds of families/default.yaml, an
unreadable obstacle) must give the same ranges along the same driven trajectory.
One later change to such worlds is on purpose: weeds the footprint reaches are
pressed down (not cast), which changed family_seed3 from its 402nd scan and
family_seed20 from its 156th; the file was regenerated with it. So it was
when the family's start pose kept the footprint off the crowns (family_seed3,
crowns 0.25 m, starts elsewhere), weeds were kept 0.1 m apart
(family_seed20), and crowns kept their clearance for the trunks' jitter
(family_seed3 again: smaller crowns), each from its first scan. A scan's
fingerprint is its number of returns and two moments of its ranges (their sum
and their sum weighted by beam index), compared to 1e-6 m: a beam that moves
by a micrometre shows, while the last-bit differences of numpy's sin, cos and
hypot kernels, which it picks by CPU (AVX2 or AVX-512, about 1e-10 m), do not.
Regenerate only on purpose:
``python3 test/pytest/test_scan_golden.py`` writes the file anew.
"""
import copy
import json
import math
import os
import sys

import numpy as np
import yaml

from orchard_sim.family import draw_world, load_family
from orchard_sim.sim import Simulator
from orchard_sim.world import load_world, parse_world
from orchard_tractor import laser_on_base, load_tractor, parse_laser_in_antenna

PKG = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
DATA = os.path.join(PKG, "test", "data")
DIGESTS = os.path.join(DATA, "scan_digests.json")
#: (label, family seed, with an obstacle); the seeds cover 1, 0.5 and 0.25 deg,
#: canopies and none, weeds and gaps.
FAMILY_CASES = (("family_seed3", 3, False), ("family_seed11", 11, True),
                ("family_seed20", 20, False), ("family_seed42", 42, False))
STEPS = 1600          # 8 s at 5 ms
SCAN_EVERY = 3        # a scan every 15 ms


def _unreadable_world():
    with open(os.path.join(PKG, "worlds", "default.yaml")) as f:
        raw = yaml.safe_load(f)
    # beside the driven track, in view
    raw["obstacles"] = [{"x": 6.0, "y": 1.1, "radius": 0.2, "surface": "unreadable"},
                        {"x": 8.0, "y": -1.1, "radius": 0.2, "appear_at_s": 3.0}]
    raw["seed"] = 5
    return parse_world(raw, "default+obstacles")


def worlds():
    """The worlds of the golden cases: {label: WorldSpec}."""
    out = {"default": load_world(os.path.join(PKG, "worlds", "default.yaml")),
           "default_unreadable": _unreadable_world()}
    fam = load_family(os.path.join(PKG, "families", "default.yaml"))
    for label, seed, obstacle in FAMILY_CASES:
        raw, _ = draw_world(fam, seed, obstacle)
        out[label] = parse_world(copy.deepcopy(raw), label)
    return out


#: |difference| allowed in a scan's moments (m): a micrometre, far above the
#: CPU-dependent last bits, far below any change of the ray-cast
TOL_M = 1e-6


def drive_digest(world):
    """Fingerprints of every scan along a weaving drive down the lane.

    :param world: the world.
    :returns: (fingerprints as an (n, 3) array: returns, sum of ranges (m),
        sum of ranges weighted by beam index / beams (m); number of scans,
        number of beams per scan).
    """
    tractor = load_tractor(os.path.join(DATA, "tractor.yaml"))
    with open(os.path.join(DATA, "calibration.yaml")) as f:
        mount = laser_on_base(tractor, parse_laser_in_antenna(yaml.safe_load(f)))
    sim = Simulator(world, tractor, mount)
    weight = None
    prints = []
    for i in range(STEPS):
        if i % 20 == 0:
            # weave along the lane: a little steering on a centreline feedback
            t = i * 0.005
            lat, head, _ = sim.truth()
            sim.command(min(1.2, 0.3 + 0.2 * t),
                        0.6 * lat + 1.2 * head + 0.06 * math.sin(0.9 * t))
        sim.step(0.005)
        if i % SCAN_EVERY == 0:
            r = np.asarray(sim.scan(), dtype=np.float64)
            if weight is None:
                weight = np.arange(len(r)) / len(r)
            seen = np.isfinite(r)
            prints.append((seen.sum(), r[seen].sum(), (r[seen] * weight[seen]).sum()))
    return np.array(prints), len(prints), len(sim.angles)


def test_scans_are_unchanged():
    with open(DIGESTS) as f:
        expected = json.load(f)
    got = {label: drive_digest(w) for label, w in worlds().items()}
    assert sorted(got) == sorted(expected)
    for label, (prints, n, beams) in got.items():
        e = expected[label]
        assert (n, beams) == (e["scans"], e["beams"]), label
        want = np.array(e["fingerprints"])
        np.testing.assert_array_equal(prints[:, 0], want[:, 0], "%s: returns changed" % label)
        worst = np.abs(prints[:, 1:] - want[:, 1:]).max()
        assert worst <= TOL_M, "%s: the scans changed (by %g m)" % (label, worst)


def test_fingerprint_sees_a_changed_seed():
    w = load_world(os.path.join(PKG, "worlds", "default.yaml"))
    a = drive_digest(w)[0]
    w.seed += 1
    assert np.abs(drive_digest(w)[0][:, 1:] - a[:, 1:]).max() > 100 * TOL_M


if __name__ == "__main__":
    table = {}
    for label, w in worlds().items():
        prints, n, beams = drive_digest(w)
        table[label] = {"fingerprints": [[int(c), round(s, 9), round(m, 9)] for c, s, m in prints],
                        "scans": n, "beams": beams, "seed": w.seed}
    with open(DIGESTS, "w") as f:
        json.dump(table, f, sort_keys=True)
        f.write("\n")
    print({label: (e["scans"], e["beams"]) for label, e in table.items()})
    sys.exit(0)
