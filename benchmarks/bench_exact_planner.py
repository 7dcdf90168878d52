"""The exact planner alone (``jerklib.plan(..., algorithm="slsqp")``, no baselines) against the
number of via points: the paper's case and random smooth 6-joint paths with the paper's limits
(``bench_long_paths.random_case``, seeds 0..S-1).

Per size: the median wall time, SLSQP's starts and iterations, the objective and feasibility of
each path, and the process's peak resident memory after the size (sizes run in increasing
order). With ``--json FILE`` the objectives are written there, for ``--compare FILE`` (another
run, e.g. of the previous commit: ``PYTHONPATH=OLD_TREE``) to print the largest relative
difference per size.

Run: ``.venv/bin/python benchmarks/bench_exact_planner.py [--sizes 6,21,101,501] [--seeds 5]``
(single-threaded BLAS).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import resource  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from bench_long_paths import random_case  # noqa: E402

import jerklib  # noqa: E402
from jerklib.outputs import markdown  # noqa: E402
from jerklib.planning import settings_with  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sizes", default="6,21,101,501")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--json")
    p.add_argument("--compare")
    args = p.parse_args()
    paper = jerklib.example_case("paper")
    other = json.load(open(args.compare)) if args.compare else {}
    found = {}
    print(markdown.header(["via points", "paths", "median wall (s)", "max wall (s)",
                           "iterations (median)", "all feasible", "peak RSS (MB)",
                           "max rel. diff to --compare"]))
    for via in (int(v) for v in args.sizes.split(",")):
        cases = [paper] if via == paper.n_intervals + 1 else []
        cases += [random_case(via, paper, seed) for seed in range(args.seeds)]
        walls, nits, feasible = [], [], True
        for k, case in enumerate(cases):
            t0 = time.perf_counter()
            r = jerklib.plan(settings_with(case, algorithm="slsqp"))
            walls.append(time.perf_counter() - t0)
            nits.append(r.optimizer.nit)
            feasible &= bool(r.feasible)
            found[f"{via}/{k}"] = r.objective_value
        diffs = [abs(found[key] - other[key]) / other[key] for key in found
                 if key.startswith(f"{via}/") and key in other]
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(markdown.row([via, len(cases), f"{np.median(walls):.3f}", f"{max(walls):.3f}",
                            int(np.median(nits)), feasible, f"{rss:.0f}",
                            f"{max(diffs):.1e}" if diffs else "-"]), flush=True)
    if args.json:
        json.dump(found, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
