"""Wall time of the external baselines on the paper case: TOPP-RA (toppra) and Ruckig.

Reports medians over ``--repeats`` runs of (a) the solver alone, as recorded in each result's
``summary["wall_time"]`` (TOPP-RA: constraint setup, reachability passes and parametrizer;
Ruckig: the five segment calculations), and (b) the whole ``toppra_baseline`` /
``ruckig_baseline`` call including spline construction, 1 kHz sampling and the limit checks.
The first call (which imports toppra/ruckig) is a warm-up and is not counted.

Run: ``.venv/bin/python benchmarks/bench_baselines.py [--repeats 7]``
"""

import argparse
import os
import platform
import statistics
import time

from jerklib.baselines.external import ruckig_baseline, toppra_baseline
from jerklib.case import load_case
from jerklib.outputs.markdown import header, row

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def bench(fn, case, repeats):
    fn(case)  # warm-up (imports)
    solver, whole = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn(case)
        whole.append(time.perf_counter() - start)
        solver.append(result.wall_time_s)
    return result, statistics.median(solver), statistics.median(whole)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    case = load_case(os.path.join(ROOT, "data", "paper_case.toml"))
    print(f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} cpus; "
          f"medians of {args.repeats}")
    print(header(["baseline", "duration (s)", "solver (ms)", "whole call (ms)", "notes"],
                 [None, "right", "right", "right", None]))
    res, solver, whole = bench(toppra_baseline, case, args.repeats)
    print(row(["TOPP-RA", f"{res.total_time:.3f}", f"{solver * 1e3:.1f}", f"{whole * 1e3:.1f}",
               f"{res.details['grid_size']} grid points"]))
    res, solver, whole = bench(ruckig_baseline, case, args.repeats)
    print(row(["Ruckig", f"{res.total_time:.3f}", f"{solver * 1e3:.2f}", f"{whole * 1e3:.1f}",
               f"{len(res.details['segment_durations'])} stop-to-stop segments"]))


if __name__ == "__main__":
    main()
