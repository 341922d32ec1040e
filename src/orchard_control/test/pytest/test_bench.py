# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""bench/run_bench (make bench) still runs against the current API: each
benchmark, with few iterations, returns a positive time, and the controller
step is measured on a running supervisor (the benchmark raises otherwise)."""
import importlib.machinery
import importlib.util
import math
import os

BENCH = os.path.join(os.path.dirname(__file__), "..", "..", "bench", "run_bench")


def load_bench():
    loader = importlib.machinery.SourceFileLoader("orchard_control_run_bench", BENCH)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def test_each_benchmark_runs_and_times_something():
    bench = load_bench()
    for fn, kw in ((bench.bench_refit, {"n": 20}), (bench.bench_update, {"n": 300}),
                   (bench.bench_step, {"n": 300})):
        value = fn(**kw)
        assert math.isfinite(value) and value > 0.0, fn.__name__
