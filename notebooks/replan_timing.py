"""Time notebook 05's compute cell: what one slider move costs (re-plan + figures).

    python notebooks/replan_timing.py [--repeats 20]

Mirrors the cell of ``05_case_study.py`` that reads the sliders: ``settings_with`` + ``plan``
(IWOA-PSO, 30 x 100 by default) and the plotly figures built from the result (Figures 4 and
9-12, the convergence curve). The Rerun recording is written by a separate cell after it and is
timed separately. Each repeat uses another K_T so nothing is cached.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from jerklib.case import load_case
from jerklib.evaluation import evaluate
from jerklib.outputs import plots
from jerklib.outputs.assemble import recording_for
from jerklib.planning import plan, settings_with

ROOT = Path(__file__).resolve().parents[1]


def compute_cell(case, before, k_t, k=0.4, population=30, iterations=100, seed=0):
    """The body of 05_case_study.py's compute cell."""
    run_case = settings_with(case, k_t=k_t, population=population, iterations=iterations,
                             seed=seed, params={"k": k})
    result = plan(run_case)
    samples = {"unoptimized (30 s)": plots.motion_samples(before.trajectory),
               "IWOA-PSO": plots.motion_samples(result.evaluation.trajectory)}
    limits = {"angle": None, "velocity": case.limits.velocity,
              "acceleration": case.limits.acceleration, "jerk": case.limits.jerk}
    figures = [plots.joint_derivative_figure(
        {name: (m.t, m.of(plots.KIND_INDEX[kind])) for name, m in samples.items()},
        kind, limits[kind]) for kind in limits]
    figures.append(plots.tool_path_figure(case.robot, {n: m.q for n, m in samples.items()},
                                          case.via_points))
    figures.append(plots.convergence_figure({"IWOA-PSO": result.optimizer.history}))
    return run_case, result, figures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    case = load_case(ROOT / "data" / "paper_case.toml")
    before = evaluate(case, case.reference_intervals)
    compute_cell(case, before, 0.7)  # warm-up: imports, first plotly figure
    cell, planning, rec = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            k_t = 0.3 + 0.6 * i / max(1, args.repeats - 1)
            t0 = time.perf_counter()
            run_case, result, _ = compute_cell(case, before, k_t)
            cell.append(time.perf_counter() - t0)
            planning.append(result.wall_time_s)
            t0 = time.perf_counter()
            recording_for(Path(tmp) / "r.rrd", run_case, result, before, None)
            rec.append(time.perf_counter() - t0)

    def fmt(xs):
        return (f"median {statistics.median(xs) * 1000:.0f} ms, max {max(xs) * 1000:.0f} ms")

    print(f"compute cell (plan + 6 figures), {args.repeats} slider moves: {fmt(cell)}")
    print(f"  of which the optimizer (plan's wall_time_s): {fmt(planning)}")
    print(f"recording cell (recording_for, .rrd): {fmt(rec)}")


if __name__ == "__main__":
    main()
