"""Assembling ``jerklib plan``'s outputs: baselines, the Rerun recording, the HTML report.

Kept apart from the numerical core: this module imports toppra, ruckig, rerun and plotly (each
lazily, through the modules that wrap them).
"""

from __future__ import annotations

import numpy as np

from jerklib import paper
from jerklib.baselines.spline_family import min_time, pareto_front, reference_optimum, summary
from jerklib.case import Case
from jerklib.evaluation import Evaluation
from jerklib.objective import TimeJerkObjective
from jerklib.planning import PlanResult

__all__ = ["baselines_for", "recording_for", "report_for"]


def baselines_for(case: Case, result: PlanResult) -> dict:
    """Every baseline of ``jerklib plan``.

    Returns
    -------
    dict
        ``summary``: the JSON-ready baselines.json content (one entry per baseline, each with
        total_time, max_jerk, mean_jerk_squared, feasible, wall_time_s, plus the Pareto front);
        ``motions``: sampled motions of the external baselines (TOPP-RA) for recording/plots.
    """
    from jerklib.baselines.external import ruckig_baseline, toppra_baseline

    out: dict = {}
    ref = reference_optimum(case, result.weights)
    ref["gap_percent"] = 100 * (result.objective_value - ref["objective"]) / abs(ref["objective"])
    out["reference_optimum"] = ref
    out["min_time"] = min_time(case, result.weights)
    motions = {}
    if case.reference_intervals is not None:
        tp = toppra_baseline(case)
        out["toppra"] = _external_summary(
            tp.summary, max_jerk="max_jerk_fd",
            mean_jerk_squared="jerk_squared_integral_over_T_sampled",
        )
        motions["toppra"] = tp
    rk = ruckig_baseline(case)
    out["ruckig"] = _external_summary(
        rk.summary, max_jerk="max_jerk", mean_jerk_squared="jerk_squared_integral_over_T"
    )
    motions["ruckig"] = rk
    if paper.is_paper_case(case):
        obj = TimeJerkObjective(case, result.weights)
        h = paper.TABLE10_AFTER
        out["paper_table10"] = summary(case, h, 0.0, objective=float(obj(h[None])[0]),
                                       printed_total_time=paper.TABLE10_TOTAL_PRINTED)
    out["pareto_front"] = pareto_front(case, objective=result.weights,
                                       t_min=out["min_time"]["total_time"])
    return {"summary": out, "motions": motions}


def _external_summary(s: dict, max_jerk: str, mean_jerk_squared: str) -> dict:
    """An external baseline's summary with the common keys first (the rest kept)."""
    common = {
        "total_time": s["duration"],
        "max_jerk": s[max_jerk],
        "mean_jerk_squared": s[mean_jerk_squared],
        "feasible": s["feasible"],
        "wall_time_s": s["wall_time"],
        "max_jerk_source": max_jerk,
    }
    return {**common, **{k: v for k, v in s.items() if k not in common}}


def _motion(traj_or_result, rate: float) -> dict:
    if hasattr(traj_or_result, "sample"):
        t, d = traj_or_result.sample(rate)
        return {"t": t, "q": d[0], "dq": d[1], "ddq": d[2], "dddq": d[3]}
    r = traj_or_result
    return {"t": r.t, "q": r.q, "dq": r.dq, "ddq": r.ddq, "dddq": r.dddq}


def recording_for(path, case: Case, result: PlanResult, before: Evaluation | None,
                  baselines: dict | None, rate: float = 100.0):
    """Write the Rerun recording: the unoptimized, optimized and TOPP-RA motions, the arm, the
    limits and the convergence curve."""
    from jerklib.outputs.recording import record

    motions = {"optimized": _motion(result.evaluation.trajectory, rate)}
    if before is not None:
        motions = {"unoptimized": _motion(before.trajectory, rate), **motions}
    if baselines is not None and "toppra" in baselines["motions"]:
        tp = baselines["motions"]["toppra"]
        step = max(1, int(round(1 / (rate * np.median(np.diff(tp.t))))))
        idx = np.unique(np.r_[np.arange(0, tp.t.size, step), tp.t.size - 1])
        motions["toppra"] = {k: getattr(tp, k)[idx] for k in ("t", "q", "dq", "ddq", "dddq")}
    return record(path, motions, robot=case.robot, limits=case.limits.as_dict(),
                  convergence=result.optimizer.history, recording_id="jerklib-plan")


def report_for(case: Case, result: PlanResult, before: Evaluation | None,
               baselines: dict | None) -> str:
    """The self-contained HTML report (see ``jerklib.outputs.report``)."""
    from jerklib.outputs.report import build_report

    return build_report(case, result, before, baselines)
