"""Long paths: exact metrics per candidate and IWOA-PSO wall time against the number
of via points (N = 6 joints, the paper's limits, random smooth paths, seed 0).

Run: ``.venv/bin/python benchmarks/bench_long_paths.py`` (single-threaded BLAS).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

import jerklib  # noqa: E402
from jerklib.memory import keep_freed_memory  # noqa: E402
from jerklib.outputs import markdown  # noqa: E402


def random_case(via: int, paper: jerklib.Case, seed: int = 0) -> jerklib.Case:
    rng = np.random.default_rng(seed)
    steps = rng.normal(0, 8, (via - 1, 6))
    P = paper.via_points[0] + np.vstack([np.zeros(6), np.cumsum(steps, axis=0)])
    return jerklib.Case(name=f"{via} via points", via_points=P, boundary={},
                        limits=paper.limits)


def metrics_seconds(case: jerklib.Case, batch: int = 30, repeats: int = 7) -> float:
    """Median wall time of exact metrics for ``batch`` random timings of ``case``, s."""
    interp = case.interpolator()
    H = np.random.default_rng(1).uniform(0.5, 2.0, (batch, case.n_intervals))
    interp.metrics(H)
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        interp.metrics(H)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main():
    keep_freed_memory()
    paper = jerklib.example_case("paper")
    print(markdown.header(["via points", "metrics, batch 30 (ms)",
                           "per candidate per interval (µs)", "IWOA-PSO 30 × 100 (s)", "T (s)",
                           "feasible"]))
    for via in (6, 21, 51, 101, 501):
        case = random_case(via, paper)
        t = metrics_seconds(case)
        t0 = time.perf_counter()
        result = jerklib.plan(case)
        wall = time.perf_counter() - t0
        print(markdown.row([via, f"{1e3 * t:.2f}", f"{1e6 * t / 30 / (via - 1):.2f}",
                            f"{wall:.2f}", f"{result.evaluation.metrics.total_time:.2f}",
                            result.feasible]))


if __name__ == "__main__":
    main()
