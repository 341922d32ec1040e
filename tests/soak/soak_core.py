# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""ROS-free core of the soak run: process sampling from /proc, counts and
gaps of the recorded topics, the results dictionary, its checks and the
plot. soak_run.py (the ROS side) feeds it; tests/pytest/test_soak_core.py
tests it.

Units: times in s (wall clock), memory in MB (10^6 bytes), CPU in percent
of one core.
"""
import bisect
import math
import os

#: bytes per MB in the figures
MB = 1e6


def read_proc(pid, proc="/proc"):
    """VmRSS and the CPU time used by one process.

    :param pid: process id
    :param proc: procfs root (tests pass a directory of fake files)
    :return: (rss MB, utime + stime s), or None when the process is gone
    """
    try:
        with open(os.path.join(proc, str(pid), "status")) as f:
            status = f.read()
        with open(os.path.join(proc, str(pid), "stat")) as f:
            stat = f.read()
    except OSError:
        return None
    rss_kb = None
    for line in status.splitlines():
        if line.startswith("VmRSS:"):
            rss_kb = float(line.split()[1])
    if rss_kb is None:          # a zombie has no VmRSS
        return None
    # the command name (field 2) may hold spaces and parentheses: split after its ')'
    fields = stat[stat.rindex(")") + 2:].split()
    utime, stime = int(fields[11]), int(fields[12])     # fields 14 and 15 of stat(5)
    ticks = os.sysconf("SC_CLK_TCK")
    return rss_kb * 1024.0 / MB, (utime + stime) / float(ticks)


class ProcessSeries:
    """Samples of one node's process: (t s, rss MB, cpu s) and its pids."""

    def __init__(self, name):
        self.name = name
        self.samples = []
        self.pids = []

    def add(self, t, pid, rss_mb, cpu_s):
        """One sample at wall time t (s) of process pid."""
        if not self.pids or self.pids[-1] != pid:
            self.pids.append(pid)
        self.samples.append((t, pid, rss_mb, cpu_s))

    def _last_pid_samples(self, t_from):
        """The samples of the newest pid from t_from (s) on (a respawn restarts the series)."""
        if not self.pids:
            return []
        pid = self.pids[-1]
        return [s for s in self.samples if s[1] == pid and s[0] >= t_from]

    def rss_growth_mb_per_h(self, t_from):
        """Least-squares slope of RSS over time from t_from (s) on, in MB/h;
        NaN with fewer than 3 samples."""
        s = self._last_pid_samples(t_from)
        return slope([x[0] for x in s], [x[2] for x in s]) * 3600.0

    def rss_mb(self):
        """(first, last) RSS in MB of the newest pid; NaNs without samples."""
        s = self._last_pid_samples(-math.inf)
        return (s[0][2], s[-1][2]) if s else (math.nan, math.nan)

    def cpu_percent(self, t_from):
        """Mean CPU use from t_from (s) on, percent of one core."""
        s = self._last_pid_samples(t_from)
        if len(s) < 2 or s[-1][0] <= s[0][0]:
            return math.nan
        return 100.0 * (s[-1][3] - s[0][3]) / (s[-1][0] - s[0][0])

    def cpu_series(self):
        """[(t s, percent of one core over the interval ending at t)] of the samples."""
        out = []
        for a, b in zip(self.samples, self.samples[1:]):
            if a[1] == b[1] and b[0] > a[0]:
                out.append((b[0], 100.0 * (b[3] - a[3]) / (b[0] - a[0])))
        return out


def slope(xs, ys):
    """Least-squares slope dy/dx; NaN with fewer than 3 points or no spread in x."""
    n = len(xs)
    if n < 3:
        return math.nan
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx <= 0.0:
        return math.nan
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def longest_gap(times):
    """Longest interval (s) between consecutive times (sorted here); 0 with fewer than 2."""
    t = sorted(times)
    return max((b - a for a, b in zip(t, t[1:])), default=0.0)


def seq_gaps(seqs):
    """Sequence numbers missing between the first and the last of seqs."""
    if not seqs:
        return 0
    return (max(seqs) - min(seqs) + 1) - len(set(seqs))


def missing_stamps(upstream, downstream, t_from):
    """Stamps of upstream (from t_from on) that downstream lacks, and
    downstream stamps that upstream never had.

    :param upstream: stamps (s) of the input messages, e.g. the scans
    :param downstream: stamps (s) of the outputs, which copy their input's stamp
    :param t_from: first stamp that counts (s), e.g. the first output's
    :return: (number missing downstream, number of stray downstream stamps)
    """
    up = set(s for s in upstream if s >= t_from)
    down = set(s for s in downstream if s >= t_from)
    return len(up - down), len(down - up)


def counts_over_time(times, t0, step):
    """Cumulative count of events (those before t0 included) at t0, t0 + step,
    ... up to the last event.

    :return: (list of t - t0 in s, list of counts)
    """
    t = sorted(times)
    if not t:
        return [], []
    xs, ys = [], []
    k = 0
    while t0 + k * step <= t[-1] + step:
        edge = t0 + k * step
        xs.append(edge - t0)
        ys.append(bisect.bisect_right(t, edge))
        k += 1
    return xs, ys


def rate_series(times, t0, step):
    """Events per second in consecutive bins of step s from t0: (bin ends - t0, rates)."""
    xs, ys = counts_over_time(times, t0, step)
    return xs[1:], [(b - a) / step for a, b in zip(ys, ys[1:])]


def run_to_json(run):
    """The run dictionary with its ProcessSeries as plain lists (for json.dump)."""
    out = dict(run)
    out["processes"] = {n: {"pids": p.pids, "samples": p.samples}
                        for n, p in run["processes"].items()}
    return out


def run_from_json(data):
    """Inverse of run_to_json."""
    run = dict(data)
    run["processes"] = {}
    for name, p in data["processes"].items():
        s = run["processes"][name] = ProcessSeries(name)
        s.pids = list(p["pids"])
        s.samples = [tuple(x) for x in p["samples"]]
    return run


def summarize(run):
    """The results dictionary of one run.

    :param run: dict with
        t_start, t_end       wall times (s) of the measured period
        warmup_s             s after t_start that RSS growth and CPU skip
        scans_sent           the emulator's counter at the end (after the unplug)
        driver_scans         the driver's own published-scan counter at the end (the
                             probe's subscription may miss the first scans: it
                             connects while the driver starts publishing)
        scan_stamps          stamps (s) of every scan received
        scan_seqs            their header.seq (the publisher's count)
        scan_recv            receive times (s) of the scans
        estimate_stamps      stamps (s) of every row_estimate
        filtered_stamps      stamps (s) of every row_estimate_filtered
        cmd_recv             receive times (s) of every cmd_vel within the period
        sent_series          [(stamp s, Scans sent)] of the emulator's diagnostics
        processes            {node: ProcessSeries}
        nodelets             {manager node: [nodelet names]}
    :return: dict (JSON-ready; NaN becomes None)
    """
    t_fit = run["t_start"] + run["warmup_s"]
    est, filt, scans = run["estimate_stamps"], run["filtered_stamps"], run["scan_stamps"]
    first_est = min(est) if est else math.inf
    first_filt = min(filt) if filt else math.inf
    scans_lost_detector, est_stray = missing_stamps(scans, est, first_est)
    est_lost_filter, filt_stray = missing_stamps(est, filt, first_filt)
    res = {
        "duration_s": run["t_end"] - run["t_start"],
        "scans_sent": run["scans_sent"],
        "scans_published": run["driver_scans"],
        "scans_received": len(scans),
        "scan_seq_first": min(run["scan_seqs"]) if run["scan_seqs"] else None,
        "scan_seq_last": max(run["scan_seqs"]) if run["scan_seqs"] else None,
        "scans_received_seq_gaps": seq_gaps(run["scan_seqs"]),
        "estimates": len(est),
        "filtered": len(filt),
        "scans_from_first_estimate": sum(1 for s in scans if s >= first_est),
        "scans_without_estimate": scans_lost_detector,
        "estimates_without_scan": est_stray,
        "estimates_from_first_filtered": sum(1 for s in est if s >= first_filt),
        "estimates_without_filtered": est_lost_filter,
        "filtered_without_estimate": filt_stray,
        "longest_scan_gap_s": longest_gap(
            [s for s in scans if run["t_start"] <= s <= run["t_end"]]),
        "longest_scan_receive_gap_s": longest_gap(
            [t for t in run["scan_recv"] if run["t_start"] <= t <= run["t_end"]]),
        "cmd_vel_count": len(run["cmd_recv"]),
        "cmd_vel_longest_gap_s": longest_gap(run["cmd_recv"]),
        "rss_growth_mb_per_h": {},
        "rss_mb": {},
        "cpu_percent": {},
        "respawns": {},
        "nodelets": run["nodelets"],
        "warmup_s": run["warmup_s"],
    }
    for name, p in sorted(run["processes"].items()):
        res["rss_growth_mb_per_h"][name] = p.rss_growth_mb_per_h(t_fit)
        res["rss_mb"][name] = p.rss_mb()[1]
        res["cpu_percent"][name] = p.cpu_percent(t_fit)
        res["respawns"][name] = max(0, len(p.pids) - 1)
    return _json_ready(res)


def _json_ready(x):
    """NaN and inf as None, recursively (JSON has neither)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_ready(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_ready(v) for v in x]
    return x


def check(res, rss_growth_max_mb_per_h, nodes_required=()):
    """What a soak must show; the failures as one line each (empty: passed).

    No scan lost between emulator and driver (the emulator may have counted
    one more, the telegram on the wire when it was unplugged at the end), the
    probe's scans without a gap in their sequence numbers, one
    estimate per scan and one filtered estimate per estimate (from the first
    of each on: the detector waits for the mount's tf), no node respawned,
    every node's RSS growth below the bound, and cmd_vel published.

    :param res: summarize()'s dictionary
    :param rss_growth_max_mb_per_h: bound on each node's RSS slope (MB/h)
    :param nodes_required: node names whose process must have been sampled
    """
    fails = []
    lost = res["scans_sent"] - res["scans_published"]
    if not 0 <= lost <= 1:
        fails.append("emulator sent %d scans, driver published %d (allowed: the same or one less)"
                     % (res["scans_sent"], res["scans_published"]))
    if res["scans_received"] == 0 or res["scans_received_seq_gaps"]:
        fails.append("%d scans received, %d missing between the first and the last"
                     % (res["scans_received"], res["scans_received_seq_gaps"]))
    if res["estimates"] == 0 or res["scans_without_estimate"] or res["estimates_without_scan"]:
        fails.append("%d estimates for %d scans from the first estimate on (%d scans without one, "
                     "%d estimates without a scan)"
                     % (res["estimates"], res["scans_from_first_estimate"],
                        res["scans_without_estimate"], res["estimates_without_scan"]))
    if (res["filtered"] == 0 or res["estimates_without_filtered"]
            or res["filtered_without_estimate"]):
        fails.append("%d filtered for %d estimates from the first filtered on (%d estimates "
                     "without one, %d filtered without an estimate)"
                     % (res["filtered"], res["estimates_from_first_filtered"],
                        res["estimates_without_filtered"], res["filtered_without_estimate"]))
    if res["cmd_vel_count"] == 0:
        fails.append("no cmd_vel")
    for name in nodes_required:
        if res["rss_growth_mb_per_h"].get(name) is None:
            fails.append("%s: no RSS samples" % name)
    for name, g in sorted(res["rss_growth_mb_per_h"].items()):
        if g is not None and g > rss_growth_max_mb_per_h:
            fails.append("%s: RSS grows %.1f MB/h (bound %.1f)"
                         % (name, g, rss_growth_max_mb_per_h))
    for name, n in sorted(res["respawns"].items()):
        if n:
            fails.append("%s: respawned %d times" % (name, n))
    return fails


def plot(run, res, path):
    """The soak figure (png): counts over time, RSS and CPU per node,
    cmd_vel rate and its longest gap.

    :param run: the dictionary given to summarize()
    :param res: summarize()'s dictionary
    :param path: output file
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t0 = run["t_start"]
    dur = max(1.0, run["t_end"] - t0)
    step = max(1.0, dur / 300.0)
    fig, ax = plt.subplots(4, 1, figsize=(10, 13), sharex=True)
    a = ax[0]
    # counts since the stack started: the probe may have missed the driver's first scans
    offset = res["scans_published"] - res["scans_received"]
    for label, times, off in (("scans published", run["scan_stamps"], offset),
                              ("estimates", run["estimate_stamps"], 0),
                              ("filtered", run["filtered_stamps"], 0)):
        xs, ys = counts_over_time(times, t0, step)
        a.plot(xs, [y + off for y in ys], label=label)
    sent = [(t - t0, n) for t, n in run["sent_series"] if t >= t0]
    a.plot([x for x, _ in sent], [n for _, n in sent], "k:", label="scans sent (emulator)")
    # where scans went without an estimate, or estimates without a filtered one
    est = set(run["estimate_stamps"])
    filt = set(run["filtered_stamps"])
    first_est = min(est) if est else math.inf
    first_filt = min(filt) if filt else math.inf
    lost = [t for t in run["scan_stamps"] if t >= first_est and t not in est]
    lost += [t for t in run["estimate_stamps"] if t >= first_filt and t not in filt]
    for t in lost:
        a.axvline(t - t0, color="m", lw=0.8)
    if lost:
        a.plot([], [], color="m", label="scan without estimate or filtered (%d)" % len(lost))
    a.set_ylabel("count since start")
    a.set_title("sent %d, published %d, estimates %d, filtered %d" % (
        res["scans_sent"], res["scans_published"], res["estimates"], res["filtered"]))
    a.legend(loc="upper left")
    # sent minus published at each emulator status (its stamp against the scans' stamps)
    stamps = sorted(run["scan_stamps"])
    b = a.twinx()
    b.plot([x for x, _ in sent],
           [n - offset - bisect.bisect_right(stamps, x + t0) for x, n in sent], "r.", ms=2)
    b.set_ylabel("sent - published (red)")
    a = ax[1]
    for name, p in sorted(run["processes"].items()):
        a.plot([s[0] - t0 for s in p.samples], [s[2] for s in p.samples], label=name)
    a.set_ylabel("RSS (MB)")
    a.legend(loc="upper left", fontsize=7, ncol=3)
    a = ax[2]
    for name, p in sorted(run["processes"].items()):
        c = p.cpu_series()
        # smoothed over about step s so a 1 h run stays readable
        k = max(1, int(round(step / max(1e-9, _mean_dt(p.samples)))))
        xs = [c[i][0] - t0 for i in range(k - 1, len(c), k)]
        ys = [sum(v for _, v in c[i - k + 1:i + 1]) / k for i in range(k - 1, len(c), k)]
        a.plot(xs, ys, label="%s %.1f %%" % (name, res["cpu_percent"].get(name) or math.nan))
    a.set_ylabel("CPU (% of one core)")
    a.legend(loc="upper left", fontsize=7, ncol=3)
    a = ax[3]
    xs, ys = rate_series(run["cmd_recv"], t0, step)
    a.plot(xs, ys, label="cmd_vel")
    a.set_ylabel("cmd_vel (1/s)")
    a.set_xlabel("wall time since start (s)")
    a.set_title("cmd_vel longest gap %.3f s" % res["cmd_vel_longest_gap_s"])
    fig.tight_layout()
    fig.savefig(path, dpi=70)
    plt.close(fig)


def _mean_dt(samples):
    """Mean interval (s) between samples; 1 with fewer than 2."""
    if len(samples) < 2:
        return 1.0
    return (samples[-1][0] - samples[0][0]) / (len(samples) - 1)
