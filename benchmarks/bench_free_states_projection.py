"""The free_states minimum time with ``free_states.project``'s default (``newton_project``
first, SLSQP's nearest point only where that costs more than ``PROJECT_COST_TOL``) against
SLSQP's projection alone (``method="slsqp"``, the code before), on the paper's case and nine
random smooth paths of 4-7 via points with the paper's limits.

    .venv/bin/python benchmarks/bench_free_states_projection.py

Each case as ``run_baselines`` runs it (from Ruckig's optimized via-point states). Prints per
case and method the minimum time T, its change against SLSQP's projection, and the time spent
projecting (wall, one run each: the machine is noisy, the ratio is what to read).
Single-threaded BLAS.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

import jerklib  # noqa: E402
from jerklib import free_states as fs  # noqa: E402
from jerklib.baselines import free_states_min_time, run_baselines  # noqa: E402
from jerklib.outputs.markdown import header, row  # noqa: E402
from jerklib.planning import plan, settings_with  # noqa: E402

PATHS = [(6, 0), (5, 0), (6, 1), (6, 2), (6, 3), (5, 4), (4, 5), (7, 6), (6, 7)]
"""(via points, seed) of the random paths: steps of N(0, 8 deg) per joint from the paper's P0."""


def random_path(via: int, seed: int, paper: jerklib.Case) -> jerklib.Case:
    steps = np.random.default_rng(seed).normal(0, 8, (via - 1, 6))
    P = paper.via_points[0] + np.vstack([np.zeros(6), np.cumsum(steps, axis=0)])
    return jerklib.Case(name=f"random, {via} via points, seed {seed}", via_points=P,
                        boundary={}, limits=paper.limits)


def main():
    paper = jerklib.example_case("paper")
    cases = [paper] + [random_path(v, s, paper) for v, s in PATHS]
    original = fs.project
    spent = []

    def timed(method):
        def project(problem, states, maxiter=fs.PROJECT_MAXITER):
            t0 = time.perf_counter()
            out = original(problem, states, maxiter, method=method)
            spent.append(time.perf_counter() - t0)
            return out
        return project

    print(header(["case", "SLSQP projection: T (s), projecting (s)",
                  "default: T (s), change, projecting (s)"]))
    try:
        for case in cases:
            case = settings_with(case, algorithm="slsqp")
            result = plan(case)
            b = run_baselines(case, result)
            args = (case, result.weights, b.entries["min_time"],
                    b.entries["ruckig_optimized_states"])
            cells = []
            for method in ("slsqp", "auto"):
                fs.project, spent[:] = timed(method), []
                _, r = free_states_min_time(*args)
                cells.append((r.total_time, sum(spent)))
            (t_old, p_old), (t_new, p_new) = cells
            print(row([case.name, f"{t_old:.5f}, {p_old:.3f}",
                       f"{t_new:.5f}, {100 * (t_new / t_old - 1):+.3f} %, {p_new:.3f}"]),
                  flush=True)
    finally:
        fs.project = original


if __name__ == "__main__":
    main()
