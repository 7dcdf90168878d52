"""The gradient planner on long paths: random smooth paths of 6 joints with
the paper's limits (``bench_long_paths.random_case``, seed 0), at 6, 21, 101 and 501 via points.

Per size: exact metrics per second (batch 30); the wall time of ``jerklib plan --algorithm
slsqp`` with every baseline (in process, files written), and of each part; the relative gap
between two independent SLSQP starts on Eq. (1) (uniform intervals, and a uniform random draw);
IWOA-PSO 30 x 100 + ``--polish`` over seeds 0..S-1: how many end within 0.1 % of the optimum.

Run: ``.venv/bin/python benchmarks/bench_gradient_planner.py [--sizes 6,21,101,501]
[--seeds 20] [--seeds-501 3]`` (single-threaded BLAS).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from bench_long_paths import metrics_seconds, random_case  # noqa: E402

import jerklib  # noqa: E402
from jerklib import gradient_planner  # noqa: E402
from jerklib.cli import main as cli  # noqa: E402
from jerklib.memory import keep_freed_memory  # noqa: E402
from jerklib.outputs import markdown  # noqa: E402
from jerklib.planning import plan, settings_with  # noqa: E402


def write_case(case: jerklib.Case, folder: Path) -> Path:
    np.savetxt(folder / "path.csv", case.via_points, delimiter=",",
               header=",".join(f"q{j + 1}" for j in range(case.n_joints)), comments="")
    lim = case.limits
    path = folder / "case.toml"
    path.write_text(f'[path]\nvia_points_file = "path.csv"\n[limits]\n'
                    f"velocity = {lim.velocity.tolist()}\n"
                    f"acceleration = {lim.acceleration.tolist()}\njerk = {lim.jerk.tolist()}\n",
                    encoding="utf-8")
    return path


def two_start_gap(case) -> tuple[float, float]:
    problem = gradient_planner.ConstrainedProblem(case)
    n = case.n_intervals
    lo, hi = case.objective.interval_bounds
    x0s = [np.full(n, 0.5 * (lo + hi)),
           np.random.default_rng(1).uniform(lo + 0.1 * (hi - lo), hi, n)]
    t0 = time.perf_counter()
    f = [gradient_planner.solve(problem, x).fun for x in x0s]
    return abs(f[0] - f[1]) / min(f), time.perf_counter() - t0


def polished(case, seeds: int, optimum: float) -> tuple[int, list]:
    within, rows = 0, []
    for seed in range(seeds):
        r = plan(settings_with(case, seed=seed), polish=True)
        gap = (r.objective_value - optimum) / optimum
        within += gap <= 1e-3
        rows.append((r.polish["before"]["objective"], r.objective_value, gap))
    return within, rows


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sizes", default="6,21,101,501")
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--seeds-501", type=int, default=3)
    args = p.parse_args()
    keep_freed_memory()
    paper = jerklib.example_case("paper")
    out = []
    for via in (int(v) for v in args.sizes.split(",")):
        case = random_case(via, paper)
        rate = 30 / metrics_seconds(case)
        with tempfile.TemporaryDirectory() as tmp:
            path = write_case(case, Path(tmp))
            t0 = time.perf_counter()
            status = cli(["plan", str(path), "--algorithm", "slsqp", "--out", f"{tmp}/out"])
            wall = time.perf_counter() - t0
            result = json.loads(Path(f"{tmp}/out/result.json").read_text())
            base = json.loads(Path(f"{tmp}/out/baselines.json").read_text())
        parts = {"plan": result["wall_time_s"],
                 **{k: v.get("wall_time_s") for k, v in base.items() if isinstance(v, dict)}}
        gap, gap_wall = two_start_gap(case)
        seeds = args.seeds if via < 501 else args.seeds_501
        within, rows = polished(case, seeds, result["objective"])
        row = {"via_points": via, "metrics_per_s": rate, "status": status, "plan_wall_s": wall,
               "parts_s": parts, "objective": result["objective"],
               "total_time": result["total_time"], "two_start_gap": gap,
               "two_start_wall_s": gap_wall, "polish_within_0.1%": f"{within}/{seeds}",
               "polish_worst_gap": max(r[2] for r in rows),
               "iwoa_pso_median_gap": float(np.median([(r[0] - result["objective"])
                                                       / result["objective"] for r in rows]))}
        out.append(row)
        print(json.dumps(row), flush=True)
    print(markdown.header(["via points", "metrics, candidates/s (batch 30)",
                           "plan --algorithm slsqp with all baselines (s)", "two-start gap",
                           "IWOA-PSO 30 × 100 + polish within 0.1 %",
                           "IWOA-PSO alone, median gap"]))
    for r in out:
        print(markdown.row([r["via_points"], f"{r['metrics_per_s']:,.0f}",
                            f"{r['plan_wall_s']:.1f}", f"{r['two_start_gap']:.1e}",
                            r["polish_within_0.1%"], f"{100 * r['iwoa_pso_median_gap']:.2g} %"]))


if __name__ == "__main__":
    main()
