"""TOPP-RA's duration against its grid: the paper's case, on the plan's own path (``toppra``)
and on the unoptimized 30 s one (``toppra_unoptimized_path``), by normalized arc length on
uniform grids of 1001 ... 20001 points, with jerklib's default (2001 points, cells around any
excess halved), and by the spline's own time (``parameter="time"``, the end refined by
``default_grid``). Each row: duration, its gap to the finest grid's, and the largest velocity
and acceleration utilization of the output sampled at 10 kHz.

Run: ``.venv/bin/python benchmarks/bench_toppra_grid.py``
"""

import time

import jerklib
from jerklib.baselines.external import toppra_baseline
from jerklib.outputs import markdown
from jerklib.planning import plan, settings_with

GRIDS = (1001, 2001, 5001, 10001, 20001)


def row(case, h, label, **kwargs):
    t0 = time.process_time()
    r = toppra_baseline(case, h, rate=10_000, **kwargs)
    d = r.to_dict()
    return (label, r.total_time, d["grid_size"], d["max_velocity_utilization"],
            d["max_acceleration_utilization"], time.process_time() - t0)


def main():
    case = jerklib.example_case("paper")
    executed = plan(settings_with(case, algorithm="slsqp")).evaluation.intervals
    for name, h in (("toppra (the plan's path)", executed),
                    ("toppra_unoptimized_path (30 s)", case.reference_intervals)):
        rows = [row(case, h, f"arc length, {g} uniform", grid_points=g) for g in GRIDS]
        rows.append(row(case, h, "arc length, default (2001, refined)"))
        rows.append(row(case, h, 'spline time, tuned grid (parameter="time")', parameter="time"))
        finest = rows[len(GRIDS) - 1][1]
        print(f"\n{name}\n")
        print(markdown.header(["grid", "points", "T (s)", "T / T(20001) - 1",
                               "max v util (10 kHz)", "max a util (10 kHz)", "CPU (s)"]))
        for label, T, g, v, a, cpu in rows:
            print(markdown.row([label, g, f"{T:.4f}", f"{T / finest - 1:+.2e}", f"{v:.6f}",
                                f"{a:.6f}", f"{cpu:.2f}"]))


if __name__ == "__main__":
    main()
