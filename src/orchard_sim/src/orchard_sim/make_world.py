# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""``make_world``: one lane of an orchard family as a world file."""

import argparse
import sys
from typing import Optional, Sequence

from orchard_sim.family import FamilyError, draw_world, dump_world, load_family
from orchard_sim.world import WorldError, parse_world


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``rosrun orchard_sim make_world --family FILE --seed N --out world.yaml``.

    Draws the lane of seed N from the family, checks that it is a valid
    world, and writes it. ``--obstacle`` / ``--no-obstacle`` force an
    obstacle in the lane or none (default: the family's obstacles.prob).
    Exit status 0, 2 on a bad family or arguments.
    """
    ap = argparse.ArgumentParser(prog="make_world",
                                 description="One lane of an orchard family as a world file.")
    ap.add_argument("--family", required=True, help="family YAML (e.g. families/default.yaml)")
    ap.add_argument("--seed", required=True, type=int, help="which lane of the family (>= 0)")
    ap.add_argument("--out", required=True, help="world YAML to write ('-': stdout)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--obstacle", dest="obstacle", action="store_true", default=None,
                   help="always place an obstacle in the lane")
    g.add_argument("--no-obstacle", dest="obstacle", action="store_false",
                   help="never place an obstacle")
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if args.seed < 0:
        sys.stderr.write("make_world: --seed must be >= 0\n")
        return 2
    try:
        fam = load_family(args.family)
    except FamilyError as e:
        sys.stderr.write("make_world: %s\n" % e)
        return 2
    world, info = draw_world(fam, args.seed, args.obstacle)
    try:
        parse_world(world, name="seed %d" % args.seed)
    except WorldError as e:   # a family that draws invalid worlds is a bug here
        sys.stderr.write("make_world: seed %d drew an invalid world: %s\n" % (args.seed, e))
        return 1
    text = dump_world(world, info, args.family, args.seed)
    if args.out == "-":
        sys.stdout.write(text)
    else:
        with open(args.out, "w") as f:
            f.write(text)
    return 0
