# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The calibrate_lms command: arguments, the calibration YAML, the residual plot, exit status.

The observations come from a CSV (:mod:`.observations`) or a bag (:mod:`.bag`),
the mount from :func:`.solver.solve`. Every error is one line on stderr,
``calibrate_lms: error: ...``, and an exit status: :data:`EXIT_BAD_INPUT` for
arguments or input that cannot be read, :data:`EXIT_UNDETERMINED` for input that
cannot determine the mount (or an output that cannot be written).
"""

import argparse
import math
import sys
from typing import Optional, Sequence, Tuple

import numpy as np

from .bag import (DEFAULT_LINE_MAX_RANGE_M, DEFAULT_MAX_TIME_OFFSET_S, DEFAULT_POSE_TOPIC,
                  DEFAULT_SCAN_TOPIC, observations_from_bag)
from .observations import (CSV_COLUMNS, ObservationFileError, read_observations_csv,
                           write_observations_csv)
from .solver import (DEFAULT_MAX_CONDITION, DEFAULT_REJECT_SIGMA, CalibrationError,
                     CalibrationResult, solve)

#: Laser height in gps_antenna (m) when neither --z nor an existing output file
#: gives one (the value of orchard_bringup/config/calibration.yaml: 0.70 m above
#: the ground, antenna at 2.40 m).
DEFAULT_Z_M = -1.70

#: Exit status of the command line tool.
EXIT_OK = 0
EXIT_UNDETERMINED = 1  #: valid input that cannot determine the mount
EXIT_BAD_INPUT = 2  #: unreadable or malformed input, bad arguments

PROG = "calibrate_lms"


def format_result_yaml(result: CalibrationResult, z: float, source: str = "") -> str:
    """The calibration file (orchard_bringup/config/calibration.yaml format).

    :param result: the solved mount
    :param z: m, laser height in gps_antenna (not observable from a planar wall)
    :param source: free text naming the input, written as a comment
    :returns: YAML text with comments
    """
    a, b, delta_deg = result.paper
    lines = [
        "# Scanner mounting calibration: pose of the laser frame in the gps_antenna",
        "# frame, as written by `rosrun orchard_perception calibrate_lms`.",
        "# REP 103: x forward, y left, yaw counter-clockwise (deg). z is measured by",
        "# hand (the wall calibration is planar).",
    ]
    if source:
        lines.append("# Solved from %s." % source)
    lines += [
        "laser_in_antenna: {x: %.4f, y: %.4f, z: %.4f, yaw_deg: %.3f}"
        % (result.x, result.y, z, result.yaw_deg),
        "# The same mount as the paper's eq. (10), a cos(psi) + b sin(psi) = E - D,",
        "# with psi = eta - nu CCW and signed distances: a = y (lateral, positive",
        "# left), b = x (forward), delta = yaw (CCW).",
        "paper: {a: %.4f, b: %.4f, delta_deg: %.3f}" % (a, b, delta_deg),
        "standard_error: {x: %.4f, y: %.4f, yaw_deg: %.3f}"
        % (result.x_std, result.y_std, result.yaw_std_deg),
        "residual_rms_m: %.4f" % result.residual_rms_m,
        "yaw_residual_rms_deg: %.3f" % result.angle_rms_deg,
        "observations_used: %d" % len(result.used),
        "# Rejected observations: 0-based index of the data row, and why.",
    ]
    if result.rejected:
        lines.append("observations_rejected:")
        for rej in result.rejected:
            lines.append("  - {index: %d, reason: \"%s\"}" % (rej.index, rej.reason))
    else:
        lines.append("observations_rejected: []")
    return "\n".join(lines) + "\n"


def plot_residuals(result: CalibrationResult, path: str) -> None:
    """Residuals per observation against the heading relative to the wall (PNG).

    Distance residuals in cm above, yaw residuals in deg below; rejected
    observations marked with a cross and their index.

    :param result: the solved mount
    :param path: output image path
    :raises OSError: if the image cannot be written
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    psi_deg = np.degrees(result.psi)
    used = np.zeros(len(psi_deg), dtype=bool)
    used[result.used] = True
    fig, (ax_d, ax_a) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    for ax, values, unit in ((ax_d, result.residuals_m * 100.0, "cm"),
                             (ax_a, result.angle_residuals_deg, "deg")):
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.plot(psi_deg[used], values[used], "o", color="tab:blue", label="used")
        if (~used).any():
            ax.plot(psi_deg[~used], values[~used], "x", color="tab:red", markersize=9,
                    label="rejected")
            for i in np.flatnonzero(~used):
                ax.annotate(str(i), (psi_deg[i], values[i]), textcoords="offset points",
                            xytext=(4, 4), fontsize=8, color="tab:red")
        ax.set_ylabel("residual (%s)" % unit)
        ax.grid(True, alpha=0.3)
    ax_d.set_title("x %.3f m, y %.3f m, yaw %.2f deg; distance RMS %.1f cm"
                   % (result.x, result.y, result.yaw_deg, result.residual_rms_m * 100.0))
    ax_d.legend(loc="best", fontsize=8)
    ax_a.set_xlabel("heading relative to the wall psi = eta - nu (deg)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def existing_z(path: str) -> Optional[float]:
    """``laser_in_antenna.z`` of an existing calibration file.

    :param path: calibration YAML
    :returns: z (m), or None if the file is missing, unreadable or has no finite z
    """
    import yaml
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
        z = float(data["laser_in_antenna"]["z"])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError):
        return None
    return z if math.isfinite(z) else None


def parse_wall(text: str) -> Tuple[float, float, float, float]:
    """The --wall argument: ``E0,N0,E1,N1`` (UTM m) as four floats.

    :param text: the argument
    :returns: ``(E0, N0, E1, N1)``
    :raises argparse.ArgumentTypeError: unless text is four finite numbers
    """
    parts = text.split(",")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError("expected E0,N0,E1,N1 (four numbers), got %r" % text)
    return values


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit with EXIT_BAD_INPUT."""

    def error(self, message):
        sys.stderr.write("%s: error: %s (see --help)\n" % (self.prog, message))
        sys.exit(EXIT_BAD_INPUT)


def build_arg_parser() -> argparse.ArgumentParser:
    """The calibrate_lms argument parser.

    :returns: the parser; its errors write one line to stderr and exit with
        :data:`EXIT_BAD_INPUT`
    """
    parser = _OneLineParser(
        prog=PROG,
        description="Solve the laser scanner's mount on the RTK-GPS antenna (x, y, yaw) "
                    "from observations of a surveyed straight wall (Barawid et al. 2007, "
                    "eqs. 5-16) and write the calibration YAML.")
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--observations", metavar="CSV",
                     help="observation table, header: " + ",".join(CSV_COLUMNS))
    src.add_argument("--bag", metavar="BAG",
                     help="recording with LaserScan and antenna PoseStamped topics")
    parser.add_argument("--wall", type=parse_wall, metavar="E0,N0,E1,N1",
                        help="two surveyed points of the wall, UTM m (required with --bag)")
    parser.add_argument("--scan-topic", default=DEFAULT_SCAN_TOPIC,
                        help="LaserScan topic (default: %(default)s)")
    parser.add_argument("--pose-topic", default=DEFAULT_POSE_TOPIC,
                        help="geometry_msgs/PoseStamped antenna pose topic in UTM "
                             "(default: %(default)s)")
    parser.add_argument("--max-time-offset", type=float, default=DEFAULT_MAX_TIME_OFFSET_S,
                        metavar="S",
                        help="largest gap from a scan to the poses around it "
                             "(default %(default)g s)")
    parser.add_argument("--line-max-range", type=float, default=DEFAULT_LINE_MAX_RANGE_M,
                        metavar="M",
                        help="with --bag: returns farther than this from the scanner are not "
                             "used for the wall line (default %(default)g m)")
    parser.add_argument("--save-observations", metavar="CSV",
                        help="with --bag: also write the paired observations as a CSV")
    parser.add_argument("--out", required=True, metavar="YAML", help="calibration file to write")
    parser.add_argument("--plot", metavar="PNG", help="residuals per observation vs heading")
    parser.add_argument("--z", type=float, default=None, metavar="M",
                        help="laser height in gps_antenna (default: from an existing --out "
                             "file, else %.2f)" % DEFAULT_Z_M)
    parser.add_argument("--reject-sigma", type=float, default=DEFAULT_REJECT_SIGMA,
                        help="outlier threshold in robust sigmas, 0 disables "
                             "(default %(default).1f)")
    parser.add_argument("--max-condition", type=float, default=DEFAULT_MAX_CONDITION,
                        help="condition number limit of the normal matrix "
                             "(default %(default).0f)")
    return parser


def _fail(status: int, message: str) -> int:
    """Write the one error line; returns status."""
    sys.stderr.write("%s: error: %s\n" % (PROG, message))
    return status


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The calibrate_lms entry point.

    :param argv: the arguments without the program name (default: ``sys.argv[1:]``)
    :returns: the exit status: :data:`EXIT_OK`, :data:`EXIT_UNDETERMINED` or
        :data:`EXIT_BAD_INPUT`
    :raises SystemExit: with :data:`EXIT_BAD_INPUT` on bad arguments, 0 after --help
    """
    args = build_arg_parser().parse_args(argv)
    try:
        if args.observations is not None:
            observations = read_observations_csv(args.observations)
            source = args.observations
        else:
            if args.wall is None:
                return _fail(EXIT_BAD_INPUT, "--bag needs --wall E0,N0,E1,N1")
            observations = observations_from_bag(
                args.bag, args.wall, scan_topic=args.scan_topic, pose_topic=args.pose_topic,
                max_time_offset=args.max_time_offset, max_range=args.line_max_range)
            source = args.bag
            if args.save_observations:
                write_observations_csv(args.save_observations, observations)
    except ObservationFileError as err:
        return _fail(EXIT_BAD_INPUT, str(err))
    except OSError as err:
        return _fail(EXIT_BAD_INPUT, str(err))

    try:
        result = solve(observations, reject_sigma=args.reject_sigma,
                       max_condition=args.max_condition)
    except CalibrationError as err:
        return _fail(EXIT_UNDETERMINED, str(err))

    z = args.z
    if z is None:
        z = existing_z(args.out)
    if z is None:
        z = DEFAULT_Z_M
    text = format_result_yaml(result, z, source)
    try:
        with open(args.out, "w") as stream:
            stream.write(text)
        if args.plot:
            plot_residuals(result, args.plot)
    except OSError as err:
        return _fail(EXIT_UNDETERMINED, "cannot write output: %s" % err)

    print("laser in gps_antenna: x %.4f m (+-%.4f), y %.4f m (+-%.4f), yaw %.3f deg (+-%.3f)"
          % (result.x, result.x_std, result.y, result.y_std, result.yaw_deg,
             result.yaw_std_deg))
    print("residual RMS %.4f m, %.3f deg; %d of %d observations used; condition %.1f"
          % (result.residual_rms_m, result.angle_rms_deg, len(result.used), len(observations),
             result.condition))
    for rej in result.rejected:
        print("rejected observation %d: %s" % (rej.index, rej.reason))
    print("wrote %s" % args.out)
    return EXIT_OK
