"""Time the seven optimizers: one run and a batch of 20 runs on the 30-D sphere (pop 30, 500 it.).

Usage::

    .venv/bin/python benchmarks/bench_optimizers.py [--repeats 5]

Prints a markdown table of medians over the repeats (the objective's own cost is included but is
tiny for the sphere).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from jerklib.optimizers import ALGORITHMS, minimize, minimize_runs
from jerklib.outputs import markdown


def sphere(X):
    return np.sum(X**2, axis=1)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    lo, hi = -100 * np.ones(30), 100 * np.ones(30)
    print(markdown.header(["algorithm", "1 run (s)", "20 runs batched (s)",
                           "per run in batch (ms)", "F1 at seed 0"], [None] + ["right"] * 4))
    for name in ALGORITHMS:
        one, batch = [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            r = minimize(sphere, lo, hi, name, pop=30, iters=500, seed=0)
            one.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            minimize_runs(sphere, lo, hi, name, pop=30, iters=500, seeds=range(20))
            batch.append(time.perf_counter() - t0)
        m1, mb = statistics.median(one), statistics.median(batch)
        print(markdown.row([name, f"{m1:.3f}", f"{mb:.3f}", f"{1000 * mb / 20:.1f}",
                            f"{r.fun:.3g}"]))


if __name__ == "__main__":
    main()
