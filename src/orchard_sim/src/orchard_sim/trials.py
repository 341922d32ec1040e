# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed trials: the paper's experiment (sec. 3.4, Tables 1-2) in simulation.

For each speed, run_trials starts the whole stack (``roslaunch orchard_bringup
sim.launch world:= speed:= rviz:=false``) with its own ROS master on a free
port, records the run with :mod:`orchard_sim.recorder`, stops the stack,
and finally writes ``report.json``, ``report.md`` and the plots. A block
world (its ``block`` key) is driven whole: sim.launch with mission:=true and
the DriveBlock goal of the world's lanes (:mod:`orchard_sim.blocks`).
"""

import argparse
import json
import math
import os
import random
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

import yaml

from . import analysis, bag_eval, blocks, campaign, family, plots
from .world import Lane, WorldError, WorldSpec, build_scene, load_world

DEFAULT_SPEEDS = "0.36,0.48,0.62,0.86,1.23,1.43"
#: The accuracy floors of the default world (ground truth): speed ->
#: (lateral RMS m, heading RMS deg).
FLOORS = {0.36: (0.05, 1.0), 1.43: (0.10, 2.0)}


_PORT_LOCK = threading.Lock()
_PORTS_GIVEN: set = set()


def _ephemeral_low() -> int:
    """The lowest port the kernel hands out to a bind on port 0 (Linux's
    ip_local_port_range; 32768 where it cannot be read)."""
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
            return int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return 32768


def free_port() -> int:
    """A free TCP port on 127.0.0.1 for a trial's master.

    :returns: a TCP port on 127.0.0.1 nobody listens on right now, not
        given to another trial of this process (parallel trials), and below the
        kernel's ephemeral range: every ROS node binds its XML-RPC and topic
        servers on ephemeral ports, and a node of one trial took the port just
        picked for the next trial's master before that master bound it."""
    low = max(1025, min(_ephemeral_low(), 65536) - 12000)
    high = max(low + 1, min(_ephemeral_low(), 65536))
    start = random.randrange(low, high)
    with _PORT_LOCK:
        # every port of the range once, from a random one on
        for k in range(high - low):
            port = low + (start - low + k) % (high - low)
            if port in _PORTS_GIVEN:
                continue
            with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
                try:
                    s.bind(("127.0.0.1", port))
                except OSError:
                    continue
            _PORTS_GIVEN.add(port)
            return port
    raise RuntimeError("no free TCP port in %d-%d for a ROS master" % (low, high - 1))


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


def record_from_json(data: Dict[str, Any], speed: float,
                     lane: Optional[Lane]) -> analysis.RunRecord:
    """RunRecord from the recorder's JSON (truth errors computed here).

    :param data: the recorder's JSON dict (see recorder.Recorder.dump).
    :param speed: the run's commanded speed (m/s).
    :param lane: the world's lane frame, for the true errors.
    :returns: the run; estimates only where valid and finite.
    """
    tr = np.array(data["truth"], dtype=float).reshape(-1, 5)
    lat, head, along = [], [], []
    for t, x, y, yaw, _v in tr:
        a, b, c = lane.truth(x, y, yaw)   # lane may be None only without truth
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
            timeout_s: float, launch: Tuple[str, str], extra: Sequence[str],
            trial_id: Optional[str] = None,
            recorder_args: Sequence[str] = ()) -> Dict[str, Any]:
    """Run the stack at one speed, isolated from other runs.

    Run the stack at one speed, isolated: its own ROS master on a free
    port, its own ROS_HOME and logs (DIR/logs/<trial>), its own emulator pty
    (sim.launch makes a unique one), ROS pinned to the loopback; several run
    at once without seeing each other.

    :param world_path: world YAML file.
    :param speed: commanded speed (m/s).
    :param out_dir: output directory (logs/, runs/ are written under it).
    :param time_scale: sim seconds per wall second.
    :param baud: emulated serial rate (baud).
    :param timeout_s: the recorder's timeout (s, sim time).
    :param launch: (package, launch file).
    :param extra: extra NAME:=VALUE launch arguments.
    :param trial_id: names the recording DIR/runs/<trial_id>.json and the logs
        (default: run_<speed>).
    :param recorder_args: extra arguments of the recorder (e.g. --stationary).
    :returns: the recorder's JSON dict.
    :raises RuntimeError: the recorder failed or the stack exited before the run.
    :raises subprocess.TimeoutExpired: the recorder outlived its wall timeout.
    """
    tag = trial_id or "run_%.2f" % speed
    log_dir = os.path.join(out_dir, "logs", tag)
    os.makedirs(log_dir, exist_ok=True)
    port = free_port()
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    env["ROS_LOG_DIR"] = log_dir
    env["ROS_HOME"] = os.path.join(log_dir, "ros")
    # the loopback only: a host name that does not resolve breaks nothing
    env["ROS_IP"] = "127.0.0.1"
    env.pop("ROS_HOSTNAME", None)
    pkg, launch_file = launch
    cmd = ["roslaunch", "-p", str(port), pkg, launch_file, "world:=%s" % world_path,
           "speed:=%g" % speed, "rviz:=false", "time_scale:=%g" % time_scale,
           "baud:=%d" % baud] + list(extra)
    rec_file = os.path.join(out_dir, "runs", "%s.json" % tag)
    os.makedirs(os.path.dirname(rec_file), exist_ok=True)
    with open(os.path.join(log_dir, "roslaunch.log"), "w") as log:
        stack = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                 start_new_session=True, preexec_fn=_default_signals)
        try:
            wall_timeout = timeout_s / time_scale * 2.0 + 60.0
            rec = subprocess.run(
                [sys.executable, "-m", "orchard_sim.recorder", "--out", rec_file,
                 "--timeout", "%g" % timeout_s, "--wall-timeout", "%g" % wall_timeout]
                + list(recorder_args),
                env=env, stdout=log, stderr=subprocess.STDOUT, timeout=wall_timeout + 60.0)
            died = stack.poll()
        finally:
            _stop(stack)
    if rec.returncode != 0 or not os.path.exists(rec_file):
        raise RuntimeError("recorder failed in trial %s (see %s/roslaunch.log)" % (tag, log_dir))
    with open(rec_file) as f:
        data = json.load(f)
    if died is not None and not data["truth"]:
        raise RuntimeError("the stack exited (%d) in trial %s before the run; see "
                           "%s/roslaunch.log" % (died, tag, log_dir))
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


@dataclass
class Trial:
    """One run of a campaign: a world at a speed."""
    trial_id: str           #: names DIR/runs/<id>.json and DIR/logs/<id>/
    world_path: str         #: the world file the run drives
    speed: float            #: m/s
    seed: Optional[int]     #: the campaign seed (None: a single world as given)
    info: Dict[str, Any]    #: what the family drew (empty for a world file)


def _world_for_seed(args: argparse.Namespace, seed: int) -> Tuple[str, Dict[str, Any]]:
    """The world file of one campaign seed, written under DIR/worlds/ (the
    same file for the same options and seed, so any machine can make it)."""
    wdir = os.path.join(args.out, "worlds")
    os.makedirs(wdir, exist_ok=True)
    if args.family:
        fam = family.load_family(args.family)
        world, info = family.draw_world(fam, seed, args.obstacle)
        path = os.path.join(wdir, "family_seed%06d.yaml" % seed)
        text = family.dump_world(world, info, args.family, seed)
    else:
        with open(args.world) as f:
            world = yaml.safe_load(f)
        world["seed"] = int(seed)
        info = {}
        stem = os.path.splitext(os.path.basename(args.world))[0]
        path = os.path.join(wdir, "%s_seed%06d.yaml" % (stem, seed))
        text = ("# %s with seed %d (run_trials --seeds)\n" % (args.world, seed)
                + yaml.safe_dump(world, sort_keys=False, default_flow_style=None))
    tmp = "%s.%d.tmp" % (path, os.getpid())
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return os.path.abspath(path), info


def plan(args: argparse.Namespace) -> List[Tuple[int, Optional[int], float]]:
    """The campaign's (index, seed, speed) cases, seed-major."""
    if not args.seeds:
        return [(i, None, v) for i, v in enumerate(args.speeds)]
    seeds = range(args.seed_start, args.seed_start + args.seeds)
    return [(i, seed, v) for i, (seed, v) in
            enumerate((seed, v) for seed in seeds for v in args.speeds)]


def trial_id(seed: Optional[int], speed: float) -> str:
    """The id of a case: run_<speed> for a single world, s<seed>_v<speed> in a campaign."""
    return "run_%.2f" % speed if seed is None else "s%06d_v%.2f" % (seed, speed)


def make_trial(args: argparse.Namespace, seed: Optional[int], speed: float) -> Trial:
    """The Trial of one case (writes the seed's world file when needed)."""
    if seed is None:
        return Trial(trial_id(None, speed), os.path.abspath(args.world), speed, None, {})
    path, info = _world_for_seed(args, seed)
    return Trial(trial_id(seed, speed), path, speed, seed, info)


def _timeout(args: argparse.Namespace, world: WorldSpec, speed: float) -> float:
    if world.block is not None:
        # every lane, the approach to the first, and per turn twice the
        # headland plus a lane's width or two (a K-turn's reversing)
        b = world.block
        lanes = sum(b.lane(i).end - b.lane(i).start for i in b.lanes)
        turns = (len(b.lanes) - 1) * (2.0 * b.headland_m + 10.0)
        return args.timeout or 2.0 * (lanes + turns + 10.0) / speed + 60.0
    lane = Lane(world)
    start_along = lane.truth(world.start_pose[0], world.start_pose[1], 0.0)[2]
    return args.timeout or 2.0 * (world.goal_along_lane - start_along) / speed + 30.0


def world_launch_args(world: WorldSpec, extra: Sequence[str]) -> List[str]:
    """The launch arguments a world needs beside the user's own.

    The driver asks the unit for its resolution (driver.yaml: 1 deg) and the
    emulator samples the simulator's scan at it, so a world's
    scanner.resolution_deg reaches the stack only when the driver is
    configured with it: ``resolution:=<deg>``, unless extra gives one.

    :param world: the world of the trial.
    :param extra: the user's NAME:=VALUE launch arguments.
    :returns: extra with the world's own added.
    """
    out = list(extra)
    if not any(a.startswith("resolution:=") for a in out):
        out.append("resolution:=%g" % world.scanner.resolution_deg)
    return out


def run_trial(args: argparse.Namespace, trial: Trial,
              launch: Tuple[str, str]) -> Dict[str, Any]:
    """Run one trial (DIR/runs/<id>.json) and print a line on it.

    :returns: the recording, with the trial's identity added.
    """
    world = load_world(trial.world_path)
    t0 = time.monotonic()
    extra, rec_args = world_launch_args(world, args.launch_args), []
    if world.block is not None:
        # the block_mission node drives the lanes; the recorder sends its goal
        extra.append("mission:=true")
        rec_args.append("--drive-block")
    data = run_one(trial.world_path, trial.speed, args.out, args.time_scale, args.baud,
                   _timeout(args, world, trial.speed), launch, extra,
                   trial.trial_id, rec_args)
    data["trial"] = {"id": trial.trial_id, "world": trial.world_path, "seed": trial.seed,
                     "speed_mps": trial.speed, "info": trial.info}
    with open(os.path.join(args.out, "runs", "%s.json" % trial.trial_id), "w") as f:
        json.dump(data, f)
    print("run_trials: %s: %s after %.1f s sim (%.1f s wall)"
          % (trial.trial_id, data.get("reason"), float(data.get("status", {}).get("t", 0.0)),
             time.monotonic() - t0), flush=True)
    return data


def stop_summary(data: Mapping[str, Any]) -> Tuple[List[str], str]:
    """The stop reasons of a recording's controller timeline.

    (stop reasons seen while driving, final reason) of a recording's
    controller timeline; reasons before the tractor first moved (waiting
    for the heartbeat or the first estimate) are not stops."""
    timeline = data.get("controller") or []
    seen, moved = [], False
    for _t, state, reason in timeline:
        if state in ("running", "gap"):
            moved = True
        if moved and reason and state in ("stopping", "stopped") and reason not in seen:
            seen.append(reason)
    final = timeline[-1][2] if timeline else ""
    return sorted(seen), final


def entry(data: Mapping[str, Any], world: WorldSpec, speed: float,
          approach_m: float) -> Tuple[Dict[str, Any], Dict[str, Any], analysis.RunRecord]:
    """The report.json entry, detail and RunRecord of one recording at a speed (m/s)."""
    trial = data.get("trial", {})
    summary = None
    if world.block is not None:
        summary = blocks.block_summary(data, world)
        rec = blocks.block_record(data, world, speed, blocks.block_completed(summary))
        goal = blocks.lane_length(world)
    else:
        rec = record_from_json(data, speed, Lane(world))
        goal = world.goal_along_lane
    run, det = analysis.run_metrics(rec, goal, world.specified_segment, approach_m)
    if summary is not None:
        run["block"] = summary
    reasons, final = stop_summary(data)
    info = trial.get("info", {})
    run.update({"trial_id": trial.get("id", trial_id(None, speed)),
                "seed": trial.get("seed"), "world": trial.get("world"),
                "left_lane": rec.left_lane, "end": data.get("reason", ""),
                "stop_reasons": reasons, "final_reason": final,
                "obstacle": bool(world.obstacles),
                "rows_end_at_goal": bool(info.get("rows_end_at_goal", False))})
    return run, det, rec


def write_report(title: str, world: Optional[WorldSpec], runs: Sequence[Dict[str, Any]],
                 details: Sequence[Dict[str, Any]],
                 records: Sequence[analysis.RunRecord], out_dir: str,
                 campaign_stats: Optional[Dict[str, Any]] = None,
                 notes: Sequence[str] = (),
                 extra: Optional[Mapping[str, Any]] = None,
                 paths: bool = True) -> Dict[str, Any]:
    """report.json, details.json, report.md and (for one world) the plots.

    :param title: what was run (the world file, or the family and seeds).
    :param world: the one world of the runs (None in a campaign of many).
    :param runs: the report entries, in case order.
    :param details: the matching detail dicts.
    :param records: the matching RunRecords (for the plots).
    :param out_dir: directory the files are written to.
    :param campaign_stats: the campaign section (campaign.summarise), if any.
    :param notes: extra lines at the end of report.md.
    :param extra: further report.json keys (stationary, recommended_speed_mps).
    :param paths: draw paths.png (the world's trees under the driven paths).
    :returns: the report dict.
    """
    report: Dict[str, Any] = {"world": title, "runs": list(runs)}
    report.update(extra or {})
    if campaign_stats is not None:
        report["campaign"] = campaign_stats
    with open(os.path.join(out_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    with open(os.path.join(out_dir, "details.json"), "w") as f:
        json.dump(list(details), f, indent=2)
    notes = list(notes)
    if world is None and records:
        # recorded runs without surveyed rows: the error plots need no world
        plots.plot_errors(records, os.path.join(out_dir, "errors_over_distance.png"))
        plots.plot_fpe(runs, os.path.join(out_dir, "fpe.png"))
        if report.get("stationary"):
            plots.plot_stationary(report["stationary"], runs, os.path.join(out_dir, "fig12.png"))
    if world is not None:
        goal = blocks.lane_length(world) if world.block is not None else world.goal_along_lane
        plots.plot_errors(records, os.path.join(out_dir, "errors_over_distance.png"))
        if paths and world.block is not None:
            plots.plot_block_paths(world, build_scene(world), records,
                                   os.path.join(out_dir, "paths.png"))
        elif paths:
            plots.plot_paths(build_scene(world), Lane(world), records, world.goal_along_lane,
                             os.path.join(out_dir, "paths.png"))
        plots.plot_fpe(runs, os.path.join(out_dir, "fpe.png"))
        spec = world.specified_segment or (0.0, goal)
        plots.plot_specified(records, spec, os.path.join(out_dir, "fig11.png"))
        if world.block is not None:
            notes += ["", "Block world: the lane figures (RMS, maxima, FPE) are over the "
                      "row-following parts of all lanes together (controller mode row, "
                      "each lane's along-lane 0 to %.1f m from its entry end); the turns are "
                      "in the Block section." % goal]
        figs = ["`errors_over_distance.png` (raw vs AR error over distance, the paper's Fig. "
                "10, with the ground truth)", "`paths.png` (driven paths over the orchard map)",
                "`fpe.png` (FPE against the AR order, Fig. 9)",
                "`fig11.png` (the specified run's AR errors with their maxima, Fig. 11)"]
        if report.get("stationary"):
            plots.plot_stationary(report["stationary"], runs, os.path.join(out_dir, "fig12.png"))
            figs.append("`fig12.png` (stationary vs moving, Fig. 12)")
        notes += ["", "Plots: " + ", ".join(figs) + "."]
    text = analysis.report_markdown(report, details, notes)
    block_lines = blocks.block_markdown(report["runs"])
    if block_lines:
        text += "\n".join(block_lines) + "\n"
    if campaign_stats is not None:
        text += "\n".join(campaign.campaign_markdown(campaign_stats)) + "\n"
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write(text)
    return report


#: Recording of the stationary run (run_trials --stationary).
STATIONARY_ID = "stationary"
#: The first seconds of the stationary run (the AR window filling) are not counted.
STATIONARY_SETTLE_S = 10.0


def parked_world(args: argparse.Namespace, world: WorldSpec) -> Tuple[str, float]:
    """Write the world with the tractor parked in the lane.

    The world with the tractor parked in the lane, on the centreline and
    along the rows, at the start of the specified run (or 5 m in): written to
    DIR/worlds/stationary.yaml.

    :returns: (path, along-lane m)."""
    with open(args.world) as f:
        raw = yaml.safe_load(f)
    along = world.specified_segment[0] if world.specified_segment else 5.0
    lane = Lane(world)
    x, y = lane.origin + along * lane.u
    raw["start_pose"] = [float(x), float(y), math.degrees(lane.yaw)]
    raw["goal_along_lane"] = along + 1000.0    # never reached
    raw.pop("obstacles", None)
    wdir = os.path.join(args.out, "worlds")
    os.makedirs(wdir, exist_ok=True)
    path = os.path.join(wdir, "stationary.yaml")
    with open(path, "w") as f:
        f.write("# %s with the tractor parked at along-lane %.2f m (run_trials --stationary)\n"
                % (args.world, along)
                + yaml.safe_dump(raw, sort_keys=False, default_flow_style=None))
    return os.path.abspath(path), along


def stationary_report(data: Mapping[str, Any], world: WorldSpec, along: float,
                      seconds: float) -> Dict[str, Any]:
    """report.json "stationary" from the parked run's recording."""
    rec = record_from_json(data, 0.0, Lane(world))
    t0 = rec.truth.t[0] if len(rec.truth.t) else 0.0

    def late(se):
        m = se.t >= t0 + STATIONARY_SETTLE_S
        return analysis.Series(se.t[m], se.lateral[m], se.heading[m])

    out = analysis.stationary_metrics(late(rec.raw), late(rec.ar))
    out = analysis._clean(out)
    out["duration_s"] = seconds
    out["along_m"] = round(along, 3)
    out["settle_s"] = STATIONARY_SETTLE_S
    return out


def record_from_bag(data: Dict[str, Any], speed: float,
                    rows: Optional[WorldSpec]) -> analysis.RunRecord:
    """RunRecord of a recorded run.

    RunRecord of a recorded run: ground truth from the surveyed pose and
    the row lines when there are both, else none (NaN) and the along-lane
    distance from the controller's odometer (bag_eval.along_from_odometer)."""
    if rows is not None and data["truth"]:
        return record_from_json(data, speed, Lane(rows))
    t, along = bag_eval.along_from_odometer(data)
    rec = record_from_json(dict(data, truth=[]), speed, None)
    nan = np.full(len(t), np.nan)
    rec.truth = analysis.Series(t, nan, nan)
    rec.truth_along = along
    rec.truth_xy = np.zeros((len(t), 2))
    rec.completed = True
    rec.outcome = "recorded"
    return rec


def _from_bags(args: argparse.Namespace, bad) -> int:
    """run_trials --from-bag: the report of recorded runs (see main)."""
    if args.rows and not args.pose_topic:
        return bad("--rows needs --pose-topic")
    rows = None
    try:
        if args.rows:
            rows = bag_eval.load_rows(args.rows)
        datas = [bag_eval.read_bag(b, args.pose_topic) for b in args.from_bag]
    except (WorldError, bag_eval.BagError) as e:
        return bad(str(e))
    spec = None
    if args.specified:
        try:
            a, b = (float(x) for x in args.specified.split(","))
        except ValueError:
            return bad("--specified: A,B in metres, got %r" % args.specified)
        spec = (a, b)
    os.makedirs(args.out, exist_ok=True)
    runs, details, records, extra = [], [], [], {}
    for path, data in zip(args.from_bag, datas):
        speed = bag_eval.commanded_speed(data)
        rec = record_from_bag(data, speed, rows)
        if speed == 0.0:
            truth = (0.0, 0.0) if rows is not None else (
                float(np.mean(rec.raw.lateral)), float(np.mean(rec.raw.heading)))
            st = analysis._clean(analysis.stationary_metrics(rec.raw, rec.ar, truth))
            st.update({"bag": os.path.abspath(path), "duration_s": rec.duration_s,
                       "about": "the surveyed pose" if rows is not None else "their mean"})
            extra["stationary"] = st
            continue
        goal = rows.goal_along_lane if rows is not None else float(np.nanmax(rec.truth_along))
        segment = rows.specified_segment if rows is not None else spec
        run, det = analysis.run_metrics(rec, goal, segment, args.approach_m)
        reasons, final = stop_summary({"controller": [r[:3] for r in data["controller"]]})
        run.update({"trial_id": os.path.splitext(os.path.basename(path))[0], "seed": None,
                    "world": os.path.abspath(path), "end": "recorded", "left_lane": False,
                    "stop_reasons": reasons, "final_reason": final, "obstacle": False,
                    "rows_end_at_goal": False, "ground_truth_source":
                    args.pose_topic if rows is not None else None})
        runs.append(run)
        details.append(det)
        records.append(rec)
    if not runs and "stationary" not in extra:
        return bad("no run in the bags")
    extra["recommended_speed_mps"] = analysis.recommended_speed(runs)
    extra["recommendation_rule"] = analysis.RECOMMENDATION_RULE
    title = "recorded: " + ", ".join(os.path.basename(b) for b in args.from_bag)
    notes = ["", "Recorded runs: %s. Ground truth: %s." % (
        ", ".join(args.from_bag),
        "the surveyed pose on %s against %s" % (args.pose_topic, args.rows) if rows is not None
        else "none (the along-lane distance is the controller's odometer from the first valid "
        "estimate)")]
    write_report(title, rows if records else None, runs, details, records, args.out, None,
                 notes, extra, paths=rows is not None)
    print("run_trials: wrote %s" % os.path.join(args.out, "report.md"))
    return 0


def _args(argv: Optional[Sequence[str]]) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="run_trials", description="Speed trials in the "
                                 "orchard simulator (the paper's Tables 1-2), one world or a "
                                 "seeded campaign over many.")
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--world", help="world YAML file")
    src.add_argument("--from-bag", nargs="+", metavar="BAG",
                     help="evaluate recorded runs (tractor.launch record:=true), one per bag; "
                     "a parked one gives the stationary figures")
    src.add_argument("--family", help="orchard family YAML (with --seeds): one generated "
                     "world per seed")
    ap.add_argument("--seeds", type=int, default=0,
                    help="repeat each case over N seeds (with --world: the world's seed; with "
                    "--family: N generated worlds)")
    ap.add_argument("--seed-start", type=int, default=0, help="first seed (default 0)")
    og = ap.add_mutually_exclusive_group()
    og.add_argument("--obstacle", dest="obstacle", action="store_true", default=None,
                    help="with --family: an obstacle in every lane")
    og.add_argument("--no-obstacle", dest="obstacle", action="store_false",
                    help="with --family: no obstacle in any lane")
    ap.add_argument("--speeds", type=parse_speeds, default=parse_speeds(DEFAULT_SPEEDS),
                    help="m/s, comma separated (default %s)" % DEFAULT_SPEEDS)
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--jobs", type=int, default=1,
                    help="trials run at once on this machine, each with its own master")
    ap.add_argument("--plan", action="store_true",
                    help="do not run: print one self-contained command per trial")
    ap.add_argument("--only", metavar="TRIAL_ID",
                    help="run just this trial of the campaign (as --plan prints it)")
    ap.add_argument("--from-runs", action="store_true",
                    help="do not run: build the report from DIR/runs/*.json")
    ap.add_argument("--stationary", type=float, default=0.0, metavar="SECONDS",
                    help="with --world: also park the tractor in the lane (speed 0, the stack "
                    "running) for SECONDS of sim time and report the stationary noise floor "
                    "(the paper's Fig. 12)")
    ap.add_argument("--pose-topic", help="with --from-bag: the surveyed pose of base_link "
                    "(nav_msgs/Odometry or geometry_msgs/PoseStamped) for ground truth")
    ap.add_argument("--rows", help="with --pose-topic: the surveyed row lines (YAML: rows, "
                    "goal_along_lane, specified_segment)")
    ap.add_argument("--specified", help="with --from-bag and no --rows: the specified run "
                    "A,B in m of odometer from the first valid estimate")
    ap.add_argument("--approach-m", type=float, default=analysis.APPROACH_M,
                    help="along-lane end (m) of the approach (default %g)" % analysis.APPROACH_M)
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
    ap.add_argument("launch_args", nargs="*", help="extra NAME:=VALUE launch arguments")
    return ap


def _plan_command(argv: Sequence[str], tid: str) -> str:
    """The command line that runs one planned trial: these options plus --only."""
    keep, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a in ("--plan", "--from-runs"):
            continue
        if a == "--jobs":
            skip = True
            continue
        if a.startswith("--jobs="):
            continue
        keep.append(a)
    return " ".join(shlex.quote(x) for x in ["rosrun", "orchard_sim", "run_trials"] + keep
                    + ["--only", tid])


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``rosrun orchard_sim run_trials --world FILE --speeds LIST --out DIR``.

    Runs the stack once per case through sim.launch (each run with its own
    ROS master on a free port) and writes DIR/report.json, DIR/report.md and,
    for one world, DIR/errors_over_distance.png and DIR/paths.png. With
    ``--seeds N`` each speed is repeated over N seeds (``--family``: N
    generated worlds) and report.json gains a "campaign" section; ``--jobs``
    runs trials at once, ``--plan`` prints one command per trial for a batch
    engine, ``--only`` runs one of them, ``--from-runs`` merges their
    recordings. Exit status 0 when every run completed (and, with
    --check-floors, met the accuracy floors), 1 otherwise, 2 on bad arguments.

    :param argv: command-line arguments (default: sys.argv[1:]).
    :returns: the exit status.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = _args(argv).parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0

    def bad(msg):
        sys.stderr.write("run_trials: %s\n" % msg)
        return 2

    if args.from_bag:
        return _from_bags(args, bad)

    if not args.time_scale > 0.0:
        return bad("--time-scale must be > 0")
    if args.family and args.seeds < 1:
        return bad("--family needs --seeds N (N >= 1)")
    if args.seeds < 0 or args.seed_start < 0 or args.jobs < 1:
        return bad("--seeds, --seed-start must be >= 0 and --jobs >= 1")
    if args.obstacle is not None and not args.family:
        return bad("--obstacle / --no-obstacle need --family")
    if args.stationary and (args.family or args.seeds):
        return bad("--stationary needs --world without --seeds")
    if args.stationary < 0.0 or 0.0 < args.stationary <= STATIONARY_SETTLE_S:
        return bad("--stationary must be longer than %g s" % STATIONARY_SETTLE_S)
    if "/" not in args.launch:
        return bad("--launch must be PKG/FILE")
    launch = tuple(args.launch.split("/", 1))
    try:
        if args.family:
            family.load_family(args.family)
            title = "%s, seeds %d-%d" % (args.family, args.seed_start,
                                         args.seed_start + args.seeds - 1)
        else:
            load_world(args.world)
            title = os.path.abspath(args.world)
    except (WorldError, family.FamilyError) as e:
        return bad(str(e))
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    cases = plan(args)
    if args.plan:
        for _i, seed, speed in cases:
            print(_plan_command(argv, trial_id(seed, speed)))
        return 0
    if args.only:
        match = [(seed, v) for _i, seed, v in cases if trial_id(seed, v) == args.only]
        if not match:
            return bad("--only %s is not a trial of this campaign" % args.only)
        cases = [(0, match[0][0], match[0][1])]

    datas: Dict[str, Dict[str, Any]] = {}
    if args.from_runs:
        for _i, seed, speed in cases:
            path = os.path.join(args.out, "runs", "%s.json" % trial_id(seed, speed))
            if not os.path.exists(path):
                return bad("--from-runs: %s is missing" % path)
            with open(path) as f:
                datas[trial_id(seed, speed)] = json.load(f)
    else:
        trials = [make_trial(args, seed, speed) for _i, seed, speed in cases]
        failed: List[str] = []
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {t.trial_id: pool.submit(run_trial, args, t, launch) for t in trials}
            for tid, fut in futures.items():
                try:
                    datas[tid] = fut.result()
                except (RuntimeError, subprocess.TimeoutExpired) as e:
                    sys.stderr.write("run_trials: %s\n" % e)
                    failed.append(tid)
        if failed:
            return 1
        if args.only:
            return 0

    runs, details, records, pace = [], [], [], []
    single = None
    for _i, seed, speed in cases:
        data = datas[trial_id(seed, speed)]
        world_path = data.get("trial", {}).get("world") or os.path.abspath(args.world)
        if seed is not None and not os.path.exists(world_path):
            world_path = make_trial(args, seed, speed).world_path
        world = load_world(world_path)
        run, det, rec = entry(data, world, speed, args.approach_m)
        runs.append(run)
        details.append(det)
        records.append(rec)
        if seed is None:
            single = world
        if data.get("wall_s"):
            pace.append("%s %.1fx" % (run["trial_id"], rec.duration_s / data["wall_s"]))
    notes = ["", "Run: time scale %g, %d baud." % (args.time_scale, args.baud)]
    if single is not None:
        notes[-1] += " World seed %d, resolution %g deg, noise %g m." % (
            single.seed, single.scanner.resolution_deg, single.scanner.noise_std)
    notes.append("Achieved sim/wall time ratio per run (the stack shares the CPU with the "
                 "simulator): %s." % (", ".join(pace) or "-"))
    stats = campaign.summarise(runs) if args.seeds else None
    extra: Dict[str, Any] = {}
    if args.stationary:
        path, along = parked_world(args, single)
        rec_path = os.path.join(args.out, "runs", "%s.json" % STATIONARY_ID)
        if args.from_runs:
            with open(rec_path) as f:
                sdata = json.load(f)
        else:
            try:
                sdata = run_one(path, 0.0, args.out, args.time_scale, args.baud,
                                args.stationary, launch,
                                world_launch_args(single, args.launch_args), STATIONARY_ID,
                                ["--stationary"])
            except (RuntimeError, subprocess.TimeoutExpired) as e:
                sys.stderr.write("run_trials: %s\n" % e)
                return 1
        extra["stationary"] = stationary_report(sdata, load_world(path), along, args.stationary)
    if single is not None and not args.seeds:
        extra["recommended_speed_mps"] = analysis.recommended_speed(runs)
        extra["recommendation_rule"] = analysis.RECOMMENDATION_RULE
    report = write_report(title, single, runs, details, records, args.out, stats, notes, extra)
    ok = all(r["completed"] and not r["collision"] for r in report["runs"]
             if not r["obstacle"])
    if args.check_floors:
        failures = analysis.check_floors(report, FLOORS)
        for f in failures:
            print("run_trials: floor missed: %s" % f)
        ok = ok and not failures
    print("run_trials: wrote %s" % os.path.join(args.out, "report.md"))
    return 0 if ok else 1
