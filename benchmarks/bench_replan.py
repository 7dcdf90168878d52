"""Time what one slider move of notebook 05 costs in the kernel (re-plan + figures).

    .venv/bin/python benchmarks/bench_replan.py [--repeats 20]

Runs what the cells of ``notebooks/05_case_study.py`` that depend on the sliders run: the
compute cell (``settings_with`` + ``plan``, IWOA-PSO, 30 x 100 by default) and the six figures
(``jerklib.outputs.plots.plan_figure`` of each of ``PLAN_FIGURES``: Figures 4 and 9-12, the
convergence curve), then marimo's own formatting of each figure for the browser (plotly's
JSON), so the timing cannot drift from the notebook. (The notebook itself builds three per
move in ``marimo run``: Figures 9-12 are tabs and only the open tab's is rebuilt; so this is
an upper bound.) The Rerun recording
(``jerklib.outputs.recording.record_plan``) is timed separately. Each repeat uses another K_T
so nothing is cached. The browser's side (slider to last figure drawn) is
``benchmarks/bench_slider.py``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from jerklib.case import example_case
from jerklib.evaluation import evaluate
from jerklib.outputs.plots import PLAN_FIGURES, plan_figure
from jerklib.outputs.recording import record_plan
from jerklib.planning import plan, settings_with


def compute_cell(case, before, k_t, k=0.4, population=30, iterations=100, seed=0):
    """The bodies of 05_case_study.py's compute cell and its figure cells (all six figures)."""
    run_case = settings_with(case, k_t=k_t, population=population, iterations=iterations,
                             seed=seed, params={"k": k})
    result = plan(run_case)
    figures = {kind: plan_figure(kind, case, result, before) for kind in PLAN_FIGURES}
    return run_case, result, figures


def to_browser(figures) -> int:
    """What marimo does with each figure cell's output: plotly's JSON (bytes, summed)."""
    import plotly.io as pio

    return sum(len(pio.to_json(f)) for f in figures.values() if f is not None)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    case = example_case("paper")  # = data/paper_case.toml, which the notebook loads
    before = evaluate(case, case.reference_intervals)
    compute_cell(case, before, 0.7)  # warm-up: imports, first plotly figure
    cell, planning, rec = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            k_t = 0.3 + 0.6 * i / max(1, args.repeats - 1)
            t0 = time.perf_counter()
            run_case, result, figures = compute_cell(case, before, k_t)
            size = to_browser(figures)
            cell.append(time.perf_counter() - t0)
            planning.append(result.wall_time_s)
            t0 = time.perf_counter()
            record_plan(Path(tmp) / "r.rrd", run_case, result, before, None)
            rec.append(time.perf_counter() - t0)

    def fmt(xs):
        return f"median {statistics.median(xs) * 1000:.0f} ms, max {max(xs) * 1000:.0f} ms"

    print(f"compute cell + {len(figures)} figure cells (plan, figures, their JSON: "
          f"{size / 1000:.0f} kB), {args.repeats} slider moves: {fmt(cell)}")
    print(f"  of which the optimizer (plan's wall_time_s): {fmt(planning)}")
    print(f"recording cell (record_plan, .rrd): {fmt(rec)}")


if __name__ == "__main__":
    main()
