#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Soak run of the whole stack on wall time (the ROS side of soak_core).

Subscribes to scan, row_estimate, row_estimate_filtered, cmd_vel and
/diagnostics first, then starts `roslaunch orchard_bringup sim.launch`
(use_sim_time false, time_scale 1, 500000 baud, arm false: the tractor stands
in the default world's lane while every node runs) against the master of
ROS_MASTER_URI, so it sees the driver's first scan. Every ~1 s it samples
VmRSS and utime + stime of the process of each node registered when the
measured period starts (pid from the node's XML-RPC
getPid; nodelets live in their manager's process). After the run it unplugs
the emulator, so the scan stream stops, waits for the counters to settle and
reads the emulator's 'Scans sent' and the driver's 'Scans' from
/diagnostics. Writes results.json and soak.png to --out.

Usage (a master must run at ROS_MASTER_URI; tests/soak/run_soak starts one):
  soak_run.py --seconds 3600 --out build/soak
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import threading
import time

import rosgraph
import rosnode
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from orchard_msgs.msg import RowEstimate
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Float64

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import soak_core  # noqa: E402

#: the nodes of sim.launch with arm:=false that must be sampled
STACK_NODES = ("/orchard_sim", "/lms2xx_emulator", "/lms_manager", "/ar_filter", "/row_controller",
               "/e_stop_source", "/mount_tf_publisher", "/robot_state_publisher",
               "/diagnostic_aggregator")


class Probe:
    """What the run publishes, recorded with wall receive times (s)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.scan_stamps, self.scan_recv, self.scan_seqs = [], [], []
        self.estimate_stamps, self.filtered_stamps = [], []
        self.cmd_recv = []
        self.emulator = []      # (receive time s, header stamp s, Scans sent)
        self.driver = []        # (receive time s, header stamp s, Scans, Scans dropped unstamped)
        # large queues: the probe must not be the one that drops
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=2000, tcp_nodelay=True)
        rospy.Subscriber("row_estimate", RowEstimate, self.on_est, queue_size=2000,
                         tcp_nodelay=True)
        rospy.Subscriber("row_estimate_filtered", RowEstimate, self.on_filt, queue_size=2000,
                         tcp_nodelay=True)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd, queue_size=2000, tcp_nodelay=True)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=200)

    def on_scan(self, msg):
        with self.lock:
            self.scan_stamps.append(msg.header.stamp.to_sec())
            self.scan_seqs.append(msg.header.seq)
            self.scan_recv.append(time.time())

    def on_est(self, msg):
        with self.lock:
            self.estimate_stamps.append(msg.header.stamp.to_sec())

    def on_filt(self, msg):
        with self.lock:
            self.filtered_stamps.append(msg.header.stamp.to_sec())

    def on_cmd(self, _msg):
        with self.lock:
            self.cmd_recv.append(time.time())

    def on_diag(self, msg):
        now = time.time()
        for s in msg.status:
            kv = {v.key: v.value for v in s.values}
            with self.lock:
                if "Scans sent" in kv:
                    self.emulator.append((now, msg.header.stamp.to_sec(), int(kv["Scans sent"])))
                elif "Scans" in kv and "Scans dropped unstamped (no ROS clock)" in kv:
                    self.driver.append((now, msg.header.stamp.to_sec(), int(kv["Scans"]),
                                        int(kv["Scans dropped unstamped (no ROS clock)"])))


def node_pids():
    """{node name: pid} of the nodes registered with the master (unreachable ones left out)."""
    out = {}
    for name in rosnode.get_node_names():
        try:
            uri = rosnode.get_api_uri(rosgraph.Master("/soak_probe"), name, skip_cache=True)
            code, _msg, pid = rosgraph.masterapi.ServerProxy(uri).getPid("/soak_probe")
            if code == 1:
                out[name] = int(pid)
        except Exception:       # a node going away between the list and the call
            continue
    return out


def nodelet_map(managers):
    """{manager: [nodelet names]} from each manager's list service."""
    from nodelet.srv import NodeletList
    out = {}
    for m in managers:
        try:
            rospy.wait_for_service(m + "/list", 5.0)
            out[m] = sorted(rospy.ServiceProxy(m + "/list", NodeletList)().nodelets)
        except Exception as e:      # noqa: B902 (reported, the run goes on)
            rospy.logwarn("soak: %s/list: %s", m, e)
    return out


def wait_for(pred, timeout_s, what):
    """Poll pred() every 0.1 s up to timeout_s (wall); raise naming what on timeout."""
    deadline = time.time() + timeout_s
    while not pred():
        if time.time() > deadline or rospy.is_shutdown():
            raise RuntimeError("soak: timed out waiting for " + what)
        time.sleep(0.1)


def _interrupt_with_parent():
    """In the roslaunch child: SIGINT when the probe dies (a test killed at
    its time limit), so the stack does not outlive it."""
    import ctypes
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGINT)     # PR_SET_PDEATHSIG


def run_soak(seconds, warmup_s=10.0, sample_s=1.0, launch_args=(), log=None):
    """Start the stack, soak it for `seconds` of wall time after its first
    filtered estimate, stop the scan stream and collect the run.

    :param seconds: measured period (s, wall)
    :param warmup_s: s from the start of the period that RSS growth and CPU skip
    :param sample_s: process sampling period (s)
    :param launch_args: extra `name:=value` arguments of sim.launch
    :param log: file for roslaunch's output (None: inherited)
    :return: the run dict for soak_core.summarize / plot
    """
    probe = Probe()
    time.sleep(1.0)     # the subscriptions registered before the first scan
    cmd = ["roslaunch", "orchard_bringup", "sim.launch", "use_sim_time:=false", "time_scale:=1",
           "baud:=500000", "arm:=false"] + list(launch_args)
    launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT if log else None,
                              start_new_session=True, preexec_fn=_interrupt_with_parent)
    try:
        return _soak(probe, launch, seconds, warmup_s, sample_s)
    finally:
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()


def _soak(probe, launch, seconds, warmup_s, sample_s):
    """The run proper (run_soak with the stack started)."""
    wait_for(lambda: probe.filtered_stamps or launch.poll() is not None, 120.0,
             "the first filtered estimate")
    if launch.poll() is not None:
        raise RuntimeError("soak: roslaunch exited with %s" % launch.returncode)
    pids = {}

    def stack_registered():
        pids.update(node_pids())
        return all(n in pids for n in STACK_NODES)
    wait_for(stack_registered, 30.0, "the stack's nodes")
    # the stack is what runs now: a tool attached later (rostopic, rviz) is not sampled
    stack = set(pids)
    nodelets = nodelet_map(["/lms_manager"])
    in_manager = set(n for v in nodelets.values() for n in v)
    procs = {}
    t_start = time.time()
    t_end = t_start + seconds
    next_pids = t_start
    while True:
        now = time.time()
        if now >= t_end or rospy.is_shutdown():
            break
        if launch.poll() is not None:
            raise RuntimeError("soak: roslaunch exited with %s" % launch.returncode)
        if now >= next_pids:        # a respawned node registers a new pid
            pids.update({n: p for n, p in node_pids().items() if n in stack})
            next_pids = now + 10.0
        for name, pid in pids.items():
            if name in in_manager or pid == os.getpid():
                continue        # a nodelet loader (the nodelet runs in the manager), the probe
            s = soak_core.read_proc(pid)
            if s is not None:
                procs.setdefault(name, soak_core.ProcessSeries(name)).add(now, pid, s[0], s[1])
        time.sleep(max(0.0, min(sample_s, t_end - time.time())))
    t_end = time.time()
    # Stop the stream: every counter then holds still. The telegram on the wire
    # at the unplug is counted sent and never arrives.
    unplug = rospy.Publisher("/lms2xx_emulator/unplug", Float64, queue_size=1, latch=True)
    wait_for(lambda: unplug.get_num_connections() > 0, 10.0, "the emulator's ~unplug")
    unplug.publish(Float64(600.0))
    t_unplug = time.time()
    wait_for(lambda: probe.emulator and probe.emulator[-1][0] > t_unplug + 2.0
             and probe.driver and probe.driver[-1][0] > t_unplug + 2.0, 15.0,
             "diagnostics after the unplug")
    time.sleep(1.0)
    with probe.lock:
        run = {
            "t_start": t_start, "t_end": t_end, "warmup_s": warmup_s,
            "scans_sent": probe.emulator[-1][2],
            "driver_scans": probe.driver[-1][2] - probe.driver[-1][3],
            "scan_stamps": list(probe.scan_stamps), "scan_recv": list(probe.scan_recv),
            "scan_seqs": list(probe.scan_seqs),
            "estimate_stamps": list(probe.estimate_stamps),
            "filtered_stamps": list(probe.filtered_stamps),
            "cmd_recv": [t for t in probe.cmd_recv if t_start <= t <= t_end],
            "sent_series": [(e[1], e[2]) for e in probe.emulator],
            "processes": procs, "nodelets": nodelets,
        }
    return run


def write(run, res, out_dir):
    """results.json and soak.png into out_dir (created)."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump(res, f, indent=2, sort_keys=True)
    soak_core.plot(run, res, os.path.join(out_dir, "soak.png"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=3600.0, help="measured period, s (wall)")
    ap.add_argument("--warmup", type=float, default=60.0,
                    help="s at the start left out of RSS growth and CPU")
    ap.add_argument("--out", default="build/soak", help="directory for results.json, soak.png")
    ap.add_argument("--rss-max", type=float, default=10.0,
                    help="bound on each node's RSS growth, MB/h (exit 1 above it)")
    ap.add_argument("--log", default=None, help="file for roslaunch's output")
    ap.add_argument("--from-run", default=None,
                    help="no run: the results and plot again from a run.json")
    ap.add_argument("launch_args", nargs="*", help="more sim.launch arguments (name:=value)")
    a = ap.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if a.from_run:
        with open(a.from_run) as f:
            run = soak_core.run_from_json(json.load(f))
    else:
        rospy.init_node("soak_probe", disable_signals=True)
        log = open(a.log, "w") if a.log else None
        run = run_soak(a.seconds, a.warmup, launch_args=a.launch_args, log=log)
        # the raw record first: a failure below leaves it for --from-run
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "run.json"), "w") as f:
            json.dump(soak_core.run_to_json(run), f)
    res = soak_core.summarize(run)
    write(run, res, a.out)
    fails = soak_core.check(res, a.rss_max, STACK_NODES)
    print(json.dumps({k: v for k, v in res.items() if not isinstance(v, dict)}, indent=1))
    for f in fails:
        print("FAIL " + f)
    print("wrote %s/results.json, %s/soak.png" % (a.out, a.out))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
