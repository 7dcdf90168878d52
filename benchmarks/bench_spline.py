"""Candidates per second of the batched exact spline evaluation, beside a scipy loop.

Paper case (N = 6 joints, n = 5 intervals). "Candidate" = one interval vector evaluated to its
exact per-joint maxima of |q'|, |q''|, |q'''| and integrals of q'''^2. The baseline is a Python
loop over candidates with ``scipy.interpolate.make_interp_spline`` plus maxima over 1,001 samples
and a trapezoid integral (approximate, and still slower).

Run: ``.venv/bin/python benchmarks/bench_spline.py`` (single-threaded BLAS is forced below).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.interpolate import make_interp_spline  # noqa: E402

from jerklib.case import load_case  # noqa: E402
from jerklib.memory import keep_freed_memory  # noqa: E402
from jerklib.outputs import markdown  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scipy_loop(P, H):
    zeros = np.zeros(P.shape[1])
    bc = ([(1, zeros), (2, zeros)], [(1, zeros), (2, zeros)])
    out = []
    for h in H:
        t = np.concatenate([[0.0], np.cumsum(h)])
        sp = make_interp_spline(t, P, k=5, bc_type=bc)
        ts = np.linspace(0, t[-1], 1001)
        d = [np.abs(sp(ts, k)).max(axis=0) for k in (1, 2, 3)]
        j = sp(ts, 3)
        d.append(np.trapezoid(j * j, ts, axis=0))
        out.append(d)
    return out


def rate(fn, count, repeats, per_call):
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return per_call / np.median(times), np.median(times)


def measure(interp, rng):
    out = {}
    for B in (30, 1000):
        H = rng.uniform(1, 8, (B, 5))
        repeats = 400 if B == 30 else 60
        out[B], _ = rate(lambda H=H: interp.metrics(H), B, repeats, B)
    return out


def main():
    case = load_case(os.path.join(ROOT, "data", "paper_case.toml"))
    interp = case.interpolator()
    rng = np.random.default_rng(0)
    loop_H = rng.uniform(1, 8, (200, 5))
    loop_rate, _ = rate(lambda: scipy_loop(case.via_points, loop_H), 200, 5, 200)
    default = measure(interp, rng)
    tuned = measure(interp, rng) if keep_freed_memory() else None
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"numpy {np.__version__}, python {platform.python_version()}")
    print(markdown.header(["batch", "jerklib, default malloc (cand/s)",
                           "jerklib, keep_freed_memory (cand/s)", "scipy loop (cand/s)",
                           "ratio (default / tuned)"], "right"))
    for B in default:
        t = tuned[B] if tuned else float("nan")
        print(markdown.row([B, f"{default[B]:,.0f}", f"{t:,.0f}", f"{loop_rate:,.0f}",
                            f"{default[B] / loop_rate:,.0f}x / {t / loop_rate:,.0f}x"]))


if __name__ == "__main__":
    main()
