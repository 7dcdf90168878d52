"""The free_states minimum time from another start and under other SLSQP settings, on the
paper's case and the nine random paths of ``bench_free_states_projection`` (issue 10, fifth
pass): what it would take for it to start before the plan ends, or to cost less.

    .venv/bin/python benchmarks/bench_free_states_variants.py [--long]

Per path: the default (``baselines.free_states_min_time``'s start, Ruckig's optimized
via-point states, and settings); the C4 spline's minimum time as the start (known while the
plan runs); SLSQP on every row from the start (``SCREEN`` 0) with 60 and 80 iterations; the
working set from 0.3 utilization. Prints T, its change against the default in %, and the wall
time (one run each: the machine is noisy, read the times as ratios). ``--long`` adds, on the
random 6-via-point path of ``bench_long_paths.random_case``, SLSQP on every row for 400 and
1,000 iterations from the default start: how far the 120 iterations the baseline spends are
from SLSQP's own end. Single-threaded BLAS.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402

from bench_free_states_projection import PATHS, random_path  # noqa: E402
from bench_long_paths import random_case  # noqa: E402

import jerklib  # noqa: E402
from jerklib import free_states as fs  # noqa: E402
from jerklib.baselines import run_baselines  # noqa: E402
from jerklib.errors import InfeasibleError  # noqa: E402
from jerklib.outputs import markdown  # noqa: E402
from jerklib.planning import plan, settings_with  # noqa: E402

VARIANTS = [  # (label, start, SCREEN, MAXITER["time"])
    ("default", "ruckig", fs.SCREEN, fs.MAXITER["time"]),
    ("C4 minimum-time start", "c4", fs.SCREEN, fs.MAXITER["time"]),
    ("every row, 60 it.", "ruckig", 0.0, 60),
    ("every row, 80 it.", "ruckig", 0.0, 80),
    ("rows from 0.3", "ruckig", 0.3, fs.MAXITER["time"]),
]


def starts_of(case):
    result = plan(case)
    b = run_baselines(case, result)
    rk, c4 = b.entries["ruckig_optimized_states"], b.entries["min_time"]
    return {"ruckig": ("Ruckig optimized states", fs.from_states(
                case, rk.details["segment_durations"], rk.details["via_velocities"],
                rk.details["via_accelerations"], fs.DEFAULT_PIECES, rk.motion)),
            "c4": ("C4 spline minimum time", fs.from_spline(case, c4.intervals,
                                                           fs.DEFAULT_PIECES))}, result.weights


def run(case, start, weights, screen, cap):
    defaults = fs.SCREEN, fs.MAXITER["time"]
    fs.SCREEN, fs.MAXITER["time"] = screen, cap
    t0 = time.perf_counter()
    try:
        return fs.min_time(case, fs.DEFAULT_PIECES, [start], weights).total_time, \
            time.perf_counter() - t0
    except InfeasibleError:
        return None, time.perf_counter() - t0
    finally:
        fs.SCREEN, fs.MAXITER["time"] = defaults


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--long", action="store_true")
    args = p.parse_args()
    paper = jerklib.example_case("paper")
    cases = [paper] + [random_path(v, s, paper) for v, s in PATHS]
    print(markdown.header(["case", *(v[0] for v in VARIANTS)]))
    for case in cases:
        case = settings_with(case, algorithm="slsqp")
        starts, weights = starts_of(case)
        cells, base = [], None
        for _, start, screen, cap in VARIANTS:
            T, wall = run(case, starts[start], weights, screen, cap)
            if T is None:
                cells.append(f"infeasible, {wall:.2f} s")
                continue
            base = base or T
            cells.append(f"{T:.5f} s ({100 * (T / base - 1):+.2f} %), {wall:.2f} s")
        print(markdown.row([case.name, *cells]), flush=True)
    if args.long:
        case = settings_with(random_case(6, paper), algorithm="slsqp")
        starts, weights = starts_of(case)
        for cap in (400, 1000):
            T, wall = run(case, starts["ruckig"], weights, 0.0, cap)
            print(f"random 6-via-point path, every row, {cap} iterations: T = {T:.5f} s, "
                  f"{wall:.1f} s")


if __name__ == "__main__":
    main()
