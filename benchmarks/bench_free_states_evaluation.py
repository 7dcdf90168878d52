"""The free_states family's evaluation (``FreeStatesProblem``: rows, Jacobian, cost) on one or
more checkouts side by side, with the SLSQP runs that spend it (issue 10, sixth pass).

    git worktree add /tmp/old REV
    .venv/bin/python benchmarks/bench_free_states_evaluation.py /tmp/old . [--rounds 5]

Each round runs every checkout once, in turn, in a child process with ``PYTHONPATH`` set to the
checkout, on the random 6-via-point path of ``bench_long_paths.random_case`` (m = 2 pieces: 148
variables, 414 rows): one evaluation at 20 points near the C4 spline's minimum time (the best
of 300 calls per point, in microseconds), ``free_states.min_time`` from that start, and
``free_states.min_jerk_at`` 10 % above the time it reaches. Prints the medians per checkout,
their ratios to the first, and whether every checkout gave the same numbers (bit for bit).
Single-threaded BLAS; byte code compiled first.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from jerklib.outputs.markdown import header, row

HERE = Path(__file__).resolve().parent

CHILD = r"""
import json, statistics, sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np
import jerklib
from bench_long_paths import random_case
from jerklib import free_states as fs
from jerklib.baselines.spline_family import min_time
from jerklib.memory import keep_freed_memory

keep_freed_memory()
case = random_case(6, jerklib.example_case("paper"))
start = fs.from_spline(case, min_time(case).intervals, 2)
problem = fs.FreeStatesProblem(case, 2, cost="time")
z0 = problem.pack(start)
points = z0 * (1 + 0.02 * np.random.default_rng(0).normal(size=(20, z0.size)))
points[:, :problem.M] = np.abs(points[:, :problem.M])
best, rows = [], []
for z in points:
    calls = []
    for _ in range(300):
        problem._z = None
        t = time.perf_counter()
        problem.utilization_jacobian(z)
        calls.append(time.perf_counter() - t)
    best.append(min(calls))
    rows.append(float(problem.utilization(z).sum()))
t = time.perf_counter()
fastest = fs.min_time(case, 2, [("C4 spline minimum time", start)])
t_min = time.perf_counter() - t
t = time.perf_counter()
jerk = fs.min_jerk_at(case, 1.1 * fastest.total_time, 2, [("minimum time", fastest.states)])
t_jerk = time.perf_counter() - t
print(json.dumps({"module": fs.__file__, "evaluation_us": 1e6 * statistics.median(best),
                  "min_time_s": t_min, "min_jerk_at_s": t_jerk,
                  "results": [fastest.total_time, jerk.mean_jerk_squared, sum(rows)]}))
"""


def main():
    p = argparse.ArgumentParser()
    p.add_argument("checkouts", nargs="+", type=Path)
    p.add_argument("--rounds", type=int, default=5)
    args = p.parse_args()
    checkouts = [c.resolve() for c in args.checkouts]
    for c in checkouts:
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(c / "jerklib")],
                       check=True)
    runs = {c: [] for c in checkouts}
    for k in range(args.rounds):
        for c in checkouts:
            env = {**os.environ, "PYTHONPATH": str(c), "OPENBLAS_NUM_THREADS": "1"}
            r = subprocess.run([sys.executable, "-c", CHILD, str(HERE)], env=env, cwd=HERE.root,
                               capture_output=True, text=True, check=True)  # cwd: not a checkout
            runs[c].append(json.loads(r.stdout))
        print(f"round {k + 1}: " + "; ".join(
            f"{c.name or c}: {runs[c][-1]['evaluation_us']:.0f} us, "
            f"{runs[c][-1]['min_time_s']:.3f} s, {runs[c][-1]['min_jerk_at_s']:.3f} s"
            for c in checkouts), flush=True)
    keys = ("evaluation_us", "min_time_s", "min_jerk_at_s")
    first = {key: statistics.median(r[key] for r in runs[checkouts[0]]) for key in keys}
    print("\n" + header(["checkout", "evaluation (us)", "min_time (s)", "min_jerk_at (s)",
                         "ratios to the first"]))
    for c in checkouts:
        med = {key: statistics.median(r[key] for r in runs[c]) for key in keys}
        print(row([c, f"{med['evaluation_us']:.0f}", f"{med['min_time_s']:.3f}",
                   f"{med['min_jerk_at_s']:.3f}",
                   " / ".join(f"{med[key] / first[key]:.2f}" for key in keys)]))
    for c in checkouts:
        print(f"{c}: {runs[c][0]['module']}")
    results = {json.dumps(r["results"]) for c in checkouts for r in runs[c]}
    print(f"\nthe same numbers on every checkout and round: {'yes' if len(results) == 1 else 'no'}"
          f" ({next(iter(results)) if len(results) == 1 else sorted(results)})")


if __name__ == "__main__":
    main()
