"""Every check of the paper's own numbers, computed by jerklib; prints markdown.

Run: ``.venv/bin/python benchmarks/paper_checks.py`` (output pasted into docs/findings.md).
"""

import numpy as np

from jerklib import paper
from jerklib.baselines.external import ruckig_baseline, toppra_baseline
from jerklib.baselines.spline_family import min_time, pareto_front, reference_optimum
from jerklib.case import load_case
from jerklib.evaluation import evaluate
from jerklib.kinematics import tool_pose
from jerklib.objective import TimeJerkObjective
from jerklib.optimizers.iwoa import inertia
from jerklib.planning import plan
from jerklib.uniform import eq4_rows, eq5_matrix

CASE = "data/paper_case.toml"


def fmt(a, d=3):
    return ", ".join(f"{x:.{d}f}" for x in np.atleast_1d(a))


def main():
    case = load_case(CASE)
    obj = TimeJerkObjective(case)
    before = evaluate(case, paper.TABLE10_BEFORE)
    table10 = evaluate(case, paper.TABLE10_AFTER)
    ref = reference_optimum(case)
    ours = plan(case)
    mt = min_time(case)
    print("| check | paper prints | jerklib computes |")
    print("|---|---|---|")
    print(f"| max joint speed, 30 s timing (deg/s) | {fmt(paper.MAX_SPEED_30S, 2)} | "
          f"{fmt(before.metrics.max_velocity)} |")
    print(f"| max jerk, 30 s timing (deg/s^3) | 'before': {fmt(paper.MAX_JERK_BEFORE_PRINTED)} | "
          f"{fmt(before.metrics.max_jerk)} |")
    print(f"| max jerk after optimization (deg/s^3) | {fmt(paper.MAX_JERK_AFTER_PRINTED)} | "
          f"Table 10 timing: {fmt(table10.metrics.max_jerk)}; ours: "
          f"{fmt(ours.evaluation.metrics.max_jerk)} |")
    print(f"| Table 10 total (s) | {paper.TABLE10_TOTAL_PRINTED} | sum of its intervals: "
          f"{paper.TABLE10_AFTER.sum():.2f} |")
    h = paper.TABLE10_AFTER
    j10 = table10.metrics.jerk_squared_integral.sum() / table10.metrics.total_time
    front = pareto_front(case, points=2, t_max=float(h.sum()))
    print(f"| Table 10: mean squared jerk sum_j int q'''^2 / T | - | {j10:.1f}; best at the same "
          f"T = {h.sum():.2f} s: {front['mean_jerk_squared'][-1]:.1f} "
          f"({100 * (1 - front['mean_jerk_squared'][-1] / j10):.1f}% less) |")
    print(f"| Eq. (1) at Table 10 / exact optimum (elastic 0.3) | - | {obj(h[None])[0]:.3f} / "
          f"{ref['objective']:.3f} (T = {ref['total_time']:.3f} s, intervals "
          f"{fmt(ref['intervals'], 2)}) |")
    print(f"| IWOA-PSO, Section IV.B settings, seed 0 | T = 19.85 s | T = "
          f"{ours.evaluation.metrics.total_time:.3f} s, f = {ours.objective_value:.3f}, gap "
          f"{100 * (ours.objective_value / ref['objective'] - 1):.1e}% |")
    print(f"| minimum time with all Table 9 limits (this spline family) | - | "
          f"{mt['total_time']:.3f} s |")
    tp = toppra_baseline(case)
    rk = ruckig_baseline(case)
    jerk_fd = max(tp.summary["max_jerk_fd"])
    print(f"| TOPP-RA (v, a limits) on the 30 s path | - | {tp.summary['duration']:.3f} s, "
          f"max abs jerk (finite differences, 1.5 ms) {jerk_fd:.3g} deg/s^3 |")
    print(f"| Ruckig, stop at every via point | - | {rk.summary['duration']:.3f} s |")
    T = tool_pose(case.robot, case.via_points[-1])
    print(f"| Eq. (22): tool position at P5 (mm) | 327.5, 182.5, 13.9 | {fmt(T[:3, 3], 1)} |")
    print(f"| Eq. (22): rotation entry (2,2) | 0.2306 | {T[1, 1]:.4f} |")
    M = eq5_matrix()
    (r, c), = np.argwhere(~np.isclose(M, paper.EQ5_MATRIX_PRINTED))
    print(f"| Eq. (5) matrix entry ({r + 1},{c + 1}) | {paper.EQ5_MATRIX_PRINTED[r, c]:g} | "
          f"{M[r, c]:g} (from scipy's uniform basis element; prefactor 1/120, printed 1/120!) |")
    vel = eq4_rows()["velocity"]
    print(f"| Eq. (4) velocity row | {paper.EQ4_ROWS_PRINTED['velocity'].astype(int).tolist()} | "
          f"{(vel / abs(vel[0])).astype(int).tolist()} (up to the factor {abs(vel[0]):g}) |")
    w = [float(inertia(t, 500, 0.4)) for t in (0, 250, 499, 500)]
    print(f"| Eq. (19), k = 0.4: 'w stays in [0.4, 0.9]' | [0.4, 0.9] | w(0) = {w[0]:.3f}, "
          f"w(t_max/2) = {w[1]:.3f}, w(t_max) = {w[3]:.3f} |")
    for elastic in (0.1, 0.2, 0.3, 0.5, 1.0):
        r = reference_optimum(case, case.objective.__class__(elastic=elastic))
        print(f"| exact optimum T with elastic = {elastic} | 19.85 s (elastic not given) | "
              f"{r['total_time']:.2f} s |")


if __name__ == "__main__":
    main()
