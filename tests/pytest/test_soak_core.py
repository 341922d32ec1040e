# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""tests/soak/soak_core.py: /proc parsing, RSS slope and CPU, counts, gaps,
and the soak's checks on synthetic runs."""
import math
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "soak"))
import soak_core  # noqa: E402


def fake_proc(tmp_path, pid, rss_kb, utime, stime, comm="a (b) c"):
    d = tmp_path / str(pid)
    d.mkdir()
    (d / "status").write_text("Name:\tx\nVmPeak:\t 9 kB\nVmRSS:\t %d kB\nThreads:\t3\n" % rss_kb)
    # fields after the comm: state ppid pgrp session tty tpgid flags minflt cminflt majflt
    # cmajflt utime stime ...
    (d / "stat").write_text("%d (%s) S 1 2 3 4 5 6 7 8 9 10 %d %d 0 0 20 0 3 0\n"
                            % (pid, comm, utime, stime))


def test_read_proc_parses_rss_and_cpu_ticks(tmp_path):
    fake_proc(tmp_path, 42, 2048, 300, 100)
    rss, cpu = soak_core.read_proc(42, str(tmp_path))
    assert rss == pytest.approx(2048 * 1024 / 1e6)
    assert cpu == pytest.approx(400.0 / os.sysconf("SC_CLK_TCK"))


def test_read_proc_gone_or_zombie(tmp_path):
    assert soak_core.read_proc(7, str(tmp_path)) is None
    d = tmp_path / "8"
    d.mkdir()
    (d / "status").write_text("Name:\tz\nState:\tZ (zombie)\n")
    (d / "stat").write_text("8 (z) Z 1 2 3 4 5 6 7 8 9 10 1 1 0\n")
    assert soak_core.read_proc(8, str(tmp_path)) is None


def test_read_proc_of_this_process():
    rss, cpu = soak_core.read_proc(os.getpid())
    assert rss > 1.0 and cpu > 0.0


def test_rss_slope_and_cpu_percent():
    p = soak_core.ProcessSeries("/n")
    for i in range(61):     # 1 MB per minute, 0.5 s of CPU per 10 s
        p.add(1000.0 + i, 5, 50.0 + i / 60.0, 3.0 + 0.05 * i)
    assert p.rss_growth_mb_per_h(1000.0) == pytest.approx(60.0)
    assert p.cpu_percent(1000.0) == pytest.approx(5.0)
    assert p.cpu_series()[0][1] == pytest.approx(5.0)
    # the warm-up is left out: a jump at the start does not count
    q = soak_core.ProcessSeries("/q")
    q.add(0.0, 5, 10.0, 0.0)
    for i in range(1, 20):
        q.add(float(i), 5, 80.0, 0.0)
    assert q.rss_growth_mb_per_h(1.0) == pytest.approx(0.0)
    assert q.rss_growth_mb_per_h(0.0) > 0.0


def test_respawn_restarts_the_series():
    p = soak_core.ProcessSeries("/n")
    for i in range(5):
        p.add(float(i), 5, 100.0, float(i))
    for i in range(5, 10):
        p.add(float(i), 6, 20.0, 0.1 * i)
    assert p.pids == [5, 6]
    assert p.rss_growth_mb_per_h(0.0) == pytest.approx(0.0)
    assert p.rss_mb() == (20.0, 20.0)


def test_gaps_and_sequence():
    assert soak_core.longest_gap([3.0, 1.0, 1.5, 2.0]) == pytest.approx(1.0)
    assert soak_core.longest_gap([1.0]) == 0.0
    assert soak_core.seq_gaps([4, 5, 6, 8, 9]) == 1
    assert soak_core.seq_gaps([]) == 0
    assert soak_core.missing_stamps([1, 2, 3, 4], [2, 4, 9], 2) == (1, 1)
    xs, ys = soak_core.counts_over_time([0.5, 1.5, 1.7, 3.2], 1.0, 1.0)
    assert xs == [0.0, 1.0, 2.0, 3.0] and ys == [1, 3, 3, 4]
    assert soak_core.rate_series([0.5, 1.5, 1.7, 3.2], 1.0, 1.0)[1] == [2.0, 0.0, 1.0]


def synthetic_run(n=750, rate=75.0, lost_detector=(), lost_filter=()):
    """10 s at 75 scans/s; the detector's first estimate at the 20th scan."""
    t0 = 1000.0
    scans = [t0 + i / rate for i in range(n)]
    est = [s for i, s in enumerate(scans) if i >= 20 and i not in lost_detector]
    filt = [s for i, s in enumerate(est) if i not in lost_filter]
    procs = {}
    for name, growth in (("/a", 0.0), ("/b", 0.001)):
        p = procs[name] = soak_core.ProcessSeries(name)
        for k in range(11):
            p.add(t0 + k, 10, 30.0 + growth * k, 0.01 * k)
    return {
        "t_start": t0, "t_end": t0 + n / rate, "warmup_s": 1.0,
        "scans_sent": n + 1, "driver_scans": n,
        "scan_stamps": scans, "scan_recv": [s + 0.01 for s in scans],
        "scan_seqs": list(range(n)),
        "estimate_stamps": est, "filtered_stamps": filt,
        "cmd_recv": [t0 + 0.1 * k for k in range(100)],
        "sent_series": [(t0 + k, 75 * k) for k in range(11)],
        "processes": procs, "nodelets": {"/m": ["/x"]},
    }


def test_clean_run_passes():
    res = soak_core.summarize(synthetic_run())
    assert res["scans_sent"] == 751 and res["scans_published"] == 750
    assert res["estimates"] == 730 and res["filtered"] == 730
    assert res["scans_from_first_estimate"] == 730
    assert res["longest_scan_gap_s"] == pytest.approx(1 / 75.0)
    assert res["cmd_vel_longest_gap_s"] == pytest.approx(0.1)
    assert res["rss_growth_mb_per_h"]["/b"] == pytest.approx(3.6)
    assert res["cpu_percent"]["/a"] == pytest.approx(1.0)
    assert soak_core.check(res, 10.0, ("/a", "/b")) == []


def test_each_loss_fails():
    run = synthetic_run()
    run["scans_sent"] = 752
    assert any("emulator sent 752" in f for f in soak_core.check(soak_core.summarize(run), 10.0))
    fails = soak_core.check(soak_core.summarize(synthetic_run(lost_detector=(300,))), 10.0)
    assert len(fails) == 1 and "1 scans without one" in fails[0]
    fails = soak_core.check(soak_core.summarize(synthetic_run(lost_filter=(5, 6))), 10.0)
    assert len(fails) == 1 and "2 estimates without one" in fails[0]
    run = synthetic_run()
    del run["scan_seqs"][100]
    assert any("1 missing" in f for f in soak_core.check(soak_core.summarize(run), 10.0))


def test_rss_bound_respawn_and_missing_node_fail():
    res = soak_core.summarize(synthetic_run())
    assert soak_core.check(res, 3.0) == ["/b: RSS grows 3.6 MB/h (bound 3.0)"]
    run = synthetic_run()
    run["processes"]["/a"].add(1011.0, 11, 30.0, 0.0)
    assert soak_core.check(soak_core.summarize(run), 10.0) == ["/a: respawned 1 times"]
    assert soak_core.check(res, 10.0, ("/c",)) == ["/c: no RSS samples"]


def test_json_round_trip_and_plot(tmp_path):
    import json
    run = synthetic_run()
    back = soak_core.run_from_json(json.loads(json.dumps(soak_core.run_to_json(run))))
    assert soak_core.summarize(back) == soak_core.summarize(run)
    res = soak_core.summarize(run)
    assert not any(isinstance(v, float) and math.isnan(v) for v in res["cpu_percent"].values())
    path = tmp_path / "soak.png"
    soak_core.plot(run, res, str(path))
    assert path.stat().st_size > 10000
