"""The README's figure: one joint of the paper's case under three timings of the same path.

    .venv/bin/python benchmarks/readme_figure.py [--out docs/paper_case.png]

Velocity, acceleration and jerk of the joint that binds at the minimum time, for the
unoptimized 30 s timing (the case's ``reference_intervals``), the exact optimum of Eq. (1)
and the spline's minimum time with every limit held; the joint's limits dashed. Uses
matplotlib (installed with toppra) and writes a PNG.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import jerklib  # noqa: E402
from jerklib.baselines.spline_family import min_time  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
KINDS = (("dq", "velocity", "deg/s"), ("ddq", "acceleration", "deg/s²"),
         ("dddq", "jerk", "deg/s³"))


def timings(case):
    """(label, intervals) of the three timings drawn."""
    optimum = jerklib.plan(jerklib.settings_with(case, algorithm="slsqp")).evaluation.intervals
    fastest = min_time(case).intervals
    return [(f"unoptimized, T = {np.sum(case.reference_intervals):.2f} s",
             case.reference_intervals),
            (f"optimum of Eq. (1), T = {np.sum(optimum):.2f} s", optimum),
            (f"minimum time, T = {np.sum(fastest):.2f} s", fastest)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "paper_case.png")
    args = parser.parse_args()
    case = jerklib.example_case("paper")
    runs = [(label, jerklib.evaluate(case, h)) for label, h in timings(case)]
    util = runs[-1][1].utilization
    j = int(np.argmax(np.max([util[kind] for _, kind, _ in KINDS], axis=0)))
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True, layout="constrained")
    for label, ev in runs:
        motion = ev.trajectory.sample(200)
        for ax, (field, _, _) in zip(axes, KINDS, strict=True):
            ax.plot(motion.t, getattr(motion, field)[:, j], label=label, lw=1.6)
    for ax, (_, kind, unit) in zip(axes, KINDS, strict=True):
        limit = case.limits.of(kind)[j]
        for sign in (-1, 1):
            ax.axhline(sign * limit, color="0.4", ls="--", lw=1)
        ax.set_ylabel(f"{kind} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{case.name}: joint {j + 1}; dashed: its limits")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(args.out)


if __name__ == "__main__":
    main()
