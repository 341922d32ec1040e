# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed trials: the paper's experiment (sec. 3.4, Tables 1-2) in simulation.

For each speed, run_trials starts the whole stack (``roslaunch orchard_bringup
sim.launch world:= speed:= rviz:=false``) with its own ROS master on a free
port, records the run with :mod:`orchard_sim.recorder`, stops the stack,
and finally writes ``report.json``, ``report.md`` and the plots.
"""

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import analysis, plots
from .world import Lane, WorldError, WorldSpec, build_scene, load_world

DEFAULT_SPEEDS = "0.36,0.48,0.62,0.86,1.23,1.43"
#: The accuracy floors of the default world (ground truth): speed ->
#: (lateral RMS m, heading RMS deg).
FLOORS = {0.36: (0.05, 1.0), 1.43: (0.10, 2.0)}


def free_port() -> int:
    """:returns: a TCP port on 127.0.0.1 nobody listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _descendants(pid):
    """PIDs of all live descendants of pid (roslaunch puts each node in its
    own session, so a process-group kill does not reach them)."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append(int(entry))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def _alive(pids):
    return [p for p in pids if os.path.exists("/proc/%d" % p)]


def _signal(pids, sig):
    for p in pids:
        try:
            os.kill(p, sig)
        except (ProcessLookupError, PermissionError):
            pass


def _stop(proc, grace_s=20.0):
    """Stop a roslaunch we started and every process it started.

    SIGINT lets roslaunch shut its nodes down (it allows each one 15 s);
    whatever is left after grace_s gets SIGTERM, then SIGKILL.
    """
    nodes = _descendants(proc.pid)
    if proc.poll() is None:
        _signal([proc.pid], signal.SIGINT)
        try:
            proc.wait(grace_s)
        except subprocess.TimeoutExpired:
            pass
    for sig in (signal.SIGTERM, signal.SIGKILL):
        left = _alive(nodes + ([proc.pid] if proc.poll() is None else []))
        if not left:
            break
        _signal(left, sig)
        deadline = time.monotonic() + 5.0
        while _alive(left) and time.monotonic() < deadline:
            time.sleep(0.1)
    if proc.poll() is None:
        proc.wait()


def _default_signals():
    # A shell that started us in the background ignores SIGINT; roslaunch
    # must see it to shut its nodes down.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def record_from_json(data: Dict[str, Any], speed: float, lane: Lane) -> analysis.RunRecord:
    """RunRecord from the recorder's JSON (truth errors computed here).

    :param data: the recorder's JSON dict (see recorder.Recorder.dump).
    :param speed: the run's commanded speed (m/s).
    :param lane: the world's lane frame, for the true errors.
    :returns: the run; estimates only where valid and finite.
    """
    tr = np.array(data["truth"], dtype=float).reshape(-1, 5)
    lat, head, along = [], [], []
    for t, x, y, yaw, _v in tr:
        a, b, c = lane.truth(x, y, yaw)
        lat.append(a)
        head.append(b)
        along.append(c)

    def est(rows):
        rows = [r for r in rows if r[1] and r[2] is not None and r[3] is not None]
        if not rows:
            return analysis.Series()
        a = np.array([[r[0], r[2], r[3]] for r in rows], dtype=float)
        return analysis.Series.of(a[:, 0], a[:, 1], a[:, 2])

    st = data.get("status", {})
    orders = data.get("ar_order", {})
    order = orders.get("lateral_error", max(orders.values()) if orders else 0)
    collision = bool(st.get("collision", False))
    left = bool(st.get("left_lane", False))
    return analysis.RunRecord(
        speed_mps=speed,
        truth=analysis.Series.of(tr[:, 0], lat, head),
        truth_along=np.array(along)[np.argsort(tr[:, 0], kind="stable")],
        truth_xy=tr[np.argsort(tr[:, 0], kind="stable")][:, 1:3],
        raw=est(data["raw"]), ar=est(data["ar"]),
        completed=bool(st.get("goal_reached", False)) and not collision and not left,
        collision=collision, left_lane=left, duration_s=float(st.get("t", 0.0)),
        ar_order=int(order), scan_stamps=np.array(data["scan"], dtype=float),
        outcome=data.get("reason", ""))


def run_one(world_path: str, speed: float, out_dir: str, time_scale: float, baud: int,
            timeout_s: float, launch: Tuple[str, str], extra: Sequence[str]) -> Dict[str, Any]:
    """Run the stack at one speed.

    :param world_path: world YAML file.
    :param speed: commanded speed (m/s).
    :param out_dir: output directory (logs/, runs/ are written under it).
    :param time_scale: sim seconds per wall second.
    :param baud: emulated serial rate (baud).
    :param timeout_s: the recorder's timeout (s, sim time).
    :param launch: (package, launch file).
    :param extra: extra NAME:=VALUE launch arguments.
    :returns: the recorder's JSON dict.
    :raises RuntimeError: the recorder failed or the stack exited before the run.
    :raises subprocess.TimeoutExpired: the recorder outlived its wall timeout.
    """
    tag = "%.2f" % speed
    log_dir = os.path.join(out_dir, "logs", tag)
    os.makedirs(log_dir, exist_ok=True)
    port = free_port()
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    env["ROS_LOG_DIR"] = log_dir
    env.setdefault("ROS_HOME", os.path.join(out_dir, "ros"))
    pkg, launch_file = launch
    cmd = ["roslaunch", "-p", str(port), pkg, launch_file, "world:=%s" % world_path,
           "speed:=%g" % speed, "rviz:=false", "time_scale:=%g" % time_scale,
           "baud:=%d" % baud] + list(extra)
    rec_file = os.path.join(out_dir, "runs", "run_%s.json" % tag)
    os.makedirs(os.path.dirname(rec_file), exist_ok=True)
    with open(os.path.join(log_dir, "roslaunch.log"), "w") as log:
        stack = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                 start_new_session=True, preexec_fn=_default_signals)
        try:
            wall_timeout = timeout_s / time_scale * 2.0 + 60.0
            rec = subprocess.run(
                [sys.executable, "-m", "orchard_sim.recorder", "--out", rec_file,
                 "--timeout", "%g" % timeout_s, "--wall-timeout", "%g" % wall_timeout],
                env=env, stdout=log, stderr=subprocess.STDOUT, timeout=wall_timeout + 60.0)
            died = stack.poll()
        finally:
            _stop(stack)
    if rec.returncode != 0 or not os.path.exists(rec_file):
        raise RuntimeError("recorder failed at %s m/s (see %s/roslaunch.log)" % (tag, log_dir))
    with open(rec_file) as f:
        data = json.load(f)
    if died is not None and not data["truth"]:
        raise RuntimeError("the stack exited (%d) at %s m/s before the run; see %s/roslaunch.log"
                           % (died, tag, log_dir))
    return data


def parse_speeds(text: str) -> List[float]:
    """'0.36,0.48' -> [0.36, 0.48]; each > 0.

    :param text: comma-separated speeds (m/s).
    :returns: the speeds (m/s).
    :raises argparse.ArgumentTypeError: a value is not a number or not > 0.
    """
    try:
        speeds = [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("--speeds: comma-separated numbers, got %r" % text)
    if not speeds or any(not s > 0.0 for s in speeds):
        raise argparse.ArgumentTypeError("--speeds: each speed must be > 0 m/s")
    return speeds


def write_report(world_path: str, world: WorldSpec, records: Sequence[analysis.RunRecord],
                 out_dir: str, notes: Sequence[str] = ()) -> Dict[str, Any]:
    """report.json, details.json, report.md and the plots from the recorded runs.

    :param world_path: world YAML file (named in the report).
    :param world: the validated world.
    :param records: the runs.
    :param out_dir: directory the files are written to.
    :param notes: extra lines at the end of report.md.
    :returns: the report dict.
    """
    runs, details = [], []
    for rec in records:
        run, det = analysis.run_metrics(rec, world.goal_along_lane, world.specified_segment)
        runs.append(run)
        details.append(det)
    report = {"world": world_path, "runs": runs}
    with open(os.path.join(out_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    with open(os.path.join(out_dir, "details.json"), "w") as f:
        json.dump(details, f, indent=2)
    plots.plot_errors(records, os.path.join(out_dir, "errors_over_distance.png"))
    plots.plot_paths(build_scene(world), Lane(world), records, world.goal_along_lane,
                     os.path.join(out_dir, "paths.png"))
    notes = list(notes) + [
        "", "Plots: `errors_over_distance.png` (raw vs AR error over distance, the paper's "
        "Fig. 10, with the ground truth), `paths.png` (driven paths over the orchard map)."]
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write(analysis.report_markdown(report, details, notes))
    return report


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``rosrun orchard_sim run_trials --world FILE --speeds LIST --out DIR``.

    Runs the stack once per speed through sim.launch (each run with its own
    ROS master on a free port) and writes DIR/report.json, DIR/report.md,
    DIR/errors_over_distance.png and DIR/paths.png. Exit status 0 when every
    run completed (and, with --check-floors, met the accuracy floors), 1
    otherwise, 2 on bad arguments.

    :param argv: command-line arguments (default: sys.argv[1:]).
    :returns: the exit status.
    """
    ap = argparse.ArgumentParser(prog="run_trials", description="Speed trials in the "
                                 "orchard simulator (the paper's Tables 1-2).")
    ap.add_argument("--world", required=True, help="world YAML file")
    ap.add_argument("--speeds", type=parse_speeds, default=parse_speeds(DEFAULT_SPEEDS),
                    help="m/s, comma separated (default %s)" % DEFAULT_SPEEDS)
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--time-scale", type=float, default=1.0,
                    help="sim seconds per wall second (default 1.0)")
    ap.add_argument("--baud", type=int, default=500000, choices=(9600, 19200, 38400, 500000),
                    help="emulated serial rate (default 500000)")
    ap.add_argument("--timeout", type=float, default=0.0,
                    help="sim seconds per run (default: 2x the drive time + 30 s)")
    ap.add_argument("--launch", default="orchard_bringup/sim.launch",
                    help="PKG/FILE of the launch file (default orchard_bringup/sim.launch)")
    ap.add_argument("--check-floors", action="store_true",
                    help="also fail unless the default world's accuracy floors hold")
    ap.add_argument("--from-runs", action="store_true",
                    help="do not run: rebuild the report from DIR/runs/*.json")
    ap.add_argument("launch_args", nargs="*", help="extra NAME:=VALUE launch arguments")
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if not args.time_scale > 0.0:
        sys.stderr.write("run_trials: --time-scale must be > 0\n")
        return 2
    world_path = os.path.abspath(args.world)
    try:
        world = load_world(world_path)
    except WorldError as e:
        sys.stderr.write("run_trials: %s\n" % e)
        return 2
    if "/" not in args.launch:
        sys.stderr.write("run_trials: --launch must be PKG/FILE\n")
        return 2
    launch = tuple(args.launch.split("/", 1))
    os.makedirs(args.out, exist_ok=True)
    lane = Lane(world)
    start_along = lane.truth(world.start_pose[0], world.start_pose[1], 0.0)[2]
    records = []
    pace = []
    for speed in args.speeds:
        timeout = args.timeout or 2.0 * (world.goal_along_lane - start_along) / speed + 30.0
        t0 = time.monotonic()
        if args.from_runs:
            with open(os.path.join(args.out, "runs", "run_%.2f.json" % speed)) as f:
                data = json.load(f)
        else:
            try:
                data = run_one(world_path, speed, args.out, args.time_scale, args.baud,
                               timeout, launch, args.launch_args)
            except (RuntimeError, subprocess.TimeoutExpired) as e:
                sys.stderr.write("run_trials: %s\n" % e)
                return 1
        rec = record_from_json(data, speed, lane)
        records.append(rec)
        if data.get("wall_s"):
            pace.append("%.2f m/s %.1fx" % (speed, rec.duration_s / data["wall_s"]))
        print("run_trials: %.2f m/s: %s after %.1f s sim (%.1f s wall), %d estimates, "
              "%d filtered" % (speed, rec.outcome, rec.duration_s, time.monotonic() - t0,
                               len(rec.raw.t), len(rec.ar.t)), flush=True)
    notes = ["", "Run: time scale %g, %d baud, world seed %d, resolution %g deg, "
             "noise %g m." % (args.time_scale, args.baud, world.seed,
                              world.scanner.resolution_deg, world.scanner.noise_std),
             "Achieved sim/wall time ratio per run (the stack shares the CPU with the "
             "simulator): %s." % (", ".join(pace) or "-")]
    report = write_report(world_path, world, records, args.out, notes)
    ok = all(r["completed"] and not r["collision"] for r in report["runs"])
    if args.check_floors:
        failures = analysis.check_floors(report, FLOORS)
        for f in failures:
            print("run_trials: floor missed: %s" % f)
        ok = ok and not failures
    print("run_trials: wrote %s" % os.path.join(args.out, "report.md"))
    return 0 if ok else 1
