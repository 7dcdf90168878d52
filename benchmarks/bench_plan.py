"""Planning speed and quality on the paper's case (Section IV.B settings).

- optimizer time: IWOA-PSO, pop 30 x 100 iterations, on Eq. (1) (median over 20 seeds);
- ``jerklib plan`` end to end with baselines, as a user runs it (subprocess, median of 3);
- quality: gap to the exact optimum (multi-start SLSQP) over seeds 0..19, and feasibility.

Run: ``.venv/bin/python benchmarks/bench_plan.py``
"""

import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

from jerklib.baselines.spline_family import reference_optimum
from jerklib.case import load_case
from jerklib.planning import plan, settings_with

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "data", "paper_case.toml")


def main():
    case = load_case(CASE)
    ref = reference_optimum(case)
    plan(case)  # warm-up
    times, gaps, feasible = [], [], []
    for seed in range(20):
        r = plan(settings_with(case, seed=seed))
        times.append(r.wall_time_s)
        gaps.append(100 * (r.objective_value - ref.objective) / ref.objective)
        feasible.append(r.feasible)
    jerklib = os.path.join(os.path.dirname(sys.executable), "jerklib")
    walls = []
    for _ in range(3):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            subprocess.run([jerklib, "plan", CASE, "--out", out], check=True,
                           stdout=subprocess.DEVNULL)
            walls.append(time.perf_counter() - t0)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
          f"{platform.python_version()}, numpy {np.__version__}")
    print(f"exact optimum (SLSQP, {ref.details['starts']} starts): f = {ref.objective:.6f}, "
          f"T = {ref.total_time:.4f} s, {ref.wall_time_s:.3f} s")
    print(f"IWOA-PSO 30 x 100 optimizer time: median {np.median(times):.4f} s "
          f"(min {min(times):.4f}, max {max(times):.4f}) over 20 seeds")
    print(f"gap to the exact optimum: median {np.median(gaps):.2e} %, max {max(gaps):.2e} %, "
          f"within 0.5 %: {sum(g <= 0.5 for g in gaps)}/20; feasible: {sum(feasible)}/20")
    print(f"jerklib plan end to end (baselines, report, recording): median "
          f"{np.median(walls):.2f} s of {[round(w, 2) for w in walls]}")


if __name__ == "__main__":
    main()
