"""Deterministic baselines inside the spline family: the exact optimum of Eq. (1), the minimum
time, and the time-jerk Pareto front (scipy.optimize SLSQP on the exact maxima).

The objective of Eq. (1) is smooth in the intervals away from switches of the arg-max, and the
problem has only n variables, so a gradient method with the exact maxima as inequality
constraints (``1 - max/limit >= 0`` per joint and kind) finds its optimum in about a second.
Gradients are central differences, all evaluated in one batched call. Every solution is made
exactly feasible afterwards by ``make_feasible`` (uniform time scaling), so the figures reported
come from trajectories that satisfy every limit under the exact check, and every reported
timing lies within ``interval_bounds``: when no start ends there feasible, the limits cannot be
met within the bounds (as far as SLSQP can tell) and ``InfeasibleError`` names the binding limit
in the words of ``jerklib.planning.PlanResult.infeasibility_message``, as ``jerklib plan`` does.

TOPP-RA and Ruckig, which leave the spline family, are in ``jerklib.baselines.external``.
"""

from __future__ import annotations

import time
import warnings
from types import SimpleNamespace

import numpy as np
from scipy.optimize import minimize

from jerklib import resources
from jerklib.baselines.summary import BaselineSummary, ParetoFront
from jerklib.case import Case, Objective
from jerklib.errors import InfeasibleError
from jerklib.evaluation import evaluate
from jerklib.objective import TimeJerkObjective
from jerklib.planning import PlanResult, make_feasible

__all__ = ["METHODS", "min_time", "pareto_front", "reference_optimum", "spline_summary"]

METHODS = {
    "reference_optimum": "exact optimum of Eq. (1): multi-start SLSQP, exact maxima as "
                         "constraints",
    "min_time": "minimum total time in the quintic B-spline family: SLSQP, every limit held",
    "paper_table10": "the paper's printed Table 10 intervals, evaluated exactly",
}


class _Batched:
    """Cost and constraints with central-difference gradients from one batched evaluation."""

    def __init__(self, obj: TimeJerkObjective, cost):
        self.obj = obj
        self.cost = cost  # (terms, H) -> (B,)
        self.limits = obj.case.limits.stacked().ravel()
        self._x = None

    def _eval(self, x):
        if self._x is not None and np.array_equal(x, self._x):
            return
        n = x.size
        eps = 1e-6 * np.maximum(np.abs(x), 1e-3)
        H = np.vstack([x, x + np.diag(eps), x - np.diag(eps)])
        H = np.clip(H, *resources.INTERVAL_RANGE)  # steps off a bound stay evaluable
        terms = self.obj.terms(H)
        f = self.cost(terms, H)
        m = self.obj.interpolator.segment_maxima(H)  # (2n+1, n, N) each
        g = 1 - (np.concatenate([m.max_velocity, m.max_acceleration, m.max_jerk], axis=2)
                 / self.limits).reshape(len(H), -1)
        d = (H[1 : n + 1] - H[n + 1 :]).diagonal()
        self._x = x.copy()
        self.f, self.df = f[0], (f[1 : n + 1] - f[n + 1 :]) / d
        self.g, self.dg = g[0], ((g[1 : n + 1] - g[n + 1 :]) / d[:, None]).T

    def fun(self, x):
        self._eval(x)
        return self.f

    def jac(self, x):
        self._eval(x)
        return self.df

    def con(self, x):
        self._eval(x)
        return self.g

    def con_jac(self, x):
        self._eval(x)
        return self.dg


def _slsqp(problem: _Batched, x0, bounds, extra_constraints=(), maxiter=300):
    cons = [{"type": "ineq", "fun": problem.con, "jac": problem.con_jac}, *extra_constraints]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return minimize(problem.fun, x0, jac=problem.jac, method="SLSQP", bounds=bounds,
                        constraints=cons, options={"maxiter": maxiter, "ftol": 1e-12})


def _starts(case: Case, lo: float, hi: float, count: int, rng: np.random.Generator):
    n = case.n_intervals
    starts = []
    if case.reference_intervals is not None:
        starts.append(np.clip(case.reference_intervals, lo, hi))
    starts.append(np.full(n, 0.5 * (lo + hi)))
    while len(starts) < count:
        starts.append(rng.uniform(lo + 0.1 * (hi - lo), hi, n))
    return starts[:count]


def _within(h: np.ndarray, hi: float) -> bool:
    """``h`` is within the upper interval bound (the tolerance of ``jerklib.planning.plan``)."""
    return bool(np.all(h <= hi * (1 + 1e-12)))


def _feasible_within(case: Case, x: np.ndarray, hi: float) -> np.ndarray | None:
    """``make_feasible(case, x)`` if that stays within the upper bound ``hi``, else None (also
    when stretching cannot meet the limits at all)."""
    try:
        h, _ = make_feasible(case, x)
    except InfeasibleError:
        return None
    return h if _within(h, hi) else None


def _infeasible(case: Case, objective: Objective, candidates) -> InfeasibleError:
    """The error for limits that no timing found within the interval bounds meets.

    Names the binding limit of the candidate (shape (n,), within the bounds) closest to
    feasible, worded as ``PlanResult.infeasibility_message``.
    """
    ev = min((evaluate(case, h) for h in candidates), key=lambda e: e.binding()[2])
    # PlanResult's own wording, applied to this evaluation (it reads only these three fields)
    view = SimpleNamespace(evaluation=ev, case=case, weights=objective)
    return InfeasibleError(PlanResult.infeasibility_message(view))


def spline_summary(case: Case, intervals, wall_time_s: float, method: str,
                   objective: float | None = None, **details) -> BaselineSummary:
    """The figures every baseline reports, from the exact evaluation of ``intervals``."""
    ev = evaluate(case, intervals)
    m = ev.metrics
    return BaselineSummary(
        method=method, total_time=float(m.total_time), max_velocity=m.max_velocity,
        max_acceleration=m.max_acceleration, max_jerk=m.max_jerk,
        mean_jerk_squared=ev.mean_jerk_squared, feasible=ev.feasible, wall_time_s=wall_time_s,
        intervals=ev.intervals, objective=objective, details=details,
    )


def reference_optimum(case: Case, objective: Objective | None = None, starts: int = 6,
                      seed: int = 0) -> dict:
    """The exact constrained optimum of Eq. (1): multi-start SLSQP, then ``make_feasible``.

    Returns a ``BaselineSummary`` with ``objective`` (Eq. (1) value, penalty 0) and
    ``details`` ``starts`` and ``converged`` (how many starts SLSQP reported successful). Its
    intervals lie within ``interval_bounds``.

    Raises
    ------
    InfeasibleError
        No start ends feasible within ``interval_bounds``; the message names the binding limit.
    """
    t0 = time.perf_counter()
    obj = TimeJerkObjective(case, objective)
    lo, hi = obj.weights.interval_bounds
    problem = _Batched(obj, lambda terms, H: terms.time + terms.jerk)
    best, converged, tried = None, 0, [np.full(case.n_intervals, hi)]
    for x0 in _starts(case, lo, hi, starts, np.random.default_rng(seed)):
        res = _slsqp(problem, x0, [(lo, hi)] * case.n_intervals)
        converged += bool(res.success)
        x = np.clip(res.x, lo, hi)
        h = _feasible_within(case, x, hi)
        if h is None:
            tried.append(x)
            continue
        f = float(obj(h)[0])
        if best is None or f < best[1]:
            best = (h, f)
    if best is None:
        raise _infeasible(case, obj.weights, tried)
    h, f = best
    return spline_summary(case, h, time.perf_counter() - t0, METHODS["reference_optimum"],
                          objective=f, starts=starts, converged=converged)


def min_time(case: Case, objective: Objective | None = None, starts: int = 4,
             seed: int = 0) -> dict:
    """The shortest total time with every limit (v, a, j) held, within this spline family and
    ``interval_bounds`` (``InfeasibleError`` as in ``reference_optimum`` when no start ends
    feasible there)."""
    t0 = time.perf_counter()
    obj = TimeJerkObjective(case, objective)
    lo, hi = obj.weights.interval_bounds
    problem = _Batched(obj, lambda terms, H: H.sum(axis=1))
    best, tried = None, [np.full(case.n_intervals, hi)]
    for x0 in _starts(case, lo, hi, starts, np.random.default_rng(seed)):
        try:
            x0, _ = make_feasible(case, x0)
        except InfeasibleError:
            pass  # SLSQP starts from the unstretched point
        res = _slsqp(problem, np.clip(x0, lo, hi), [(lo, hi)] * case.n_intervals)
        x = np.clip(res.x, lo, hi)
        h = _feasible_within(case, x, hi)
        if h is None:
            tried.append(x)
            continue
        if best is None or h.sum() < best.sum():
            best = h
    if best is None:
        raise _infeasible(case, obj.weights, tried)
    return spline_summary(case, best, time.perf_counter() - t0, METHODS["min_time"])


def pareto_front(case: Case, points: int = 25, t_max: float | None = None,
                 objective: Objective | None = None, t_min: float | None = None) -> dict:
    """Time against mean squared jerk: an epsilon-constraint sweep on T with SLSQP.

    For each total time T_k from the minimum time to ``t_max`` (default: the reference timing's
    total, else 30 s, and at least twice the minimum time; never beyond the interval bounds
    allow) it minimizes sum_j integral q_j'''^2 dt / T subject to sum(t_i) = T_k and
    every limit. The paper names multi-objective optimization as its future work. Points whose
    timing would leave ``interval_bounds`` are left out.

    Returns
    -------
    ParetoFront

    Raises
    ------
    InfeasibleError
        No point of the sweep is feasible within ``interval_bounds``.
    """
    t0 = time.perf_counter()
    obj = TimeJerkObjective(case, objective)
    lo, hi = obj.weights.interval_bounds
    n = case.n_intervals
    if t_min is None:  # callers that have min_time(case, objective) pass its total_time
        t_min = min_time(case, objective).total_time
    if t_max is None:
        t_max = float(case.reference_intervals.sum()) if case.reference_intervals is not None \
            else 30.0
        t_max = max(t_max, 2 * t_min)
    t_max = max(min(t_max, hi * n), t_min)
    problem = _Batched(
        obj, lambda terms, H: terms.metrics.jerk_squared_integral.sum(axis=1) / H.sum(axis=1)
    )
    T_grid = np.linspace(t_min, t_max, points)
    out_T, out_J, out_h, tried = [], [], [], [np.full(n, hi)]
    prev = None
    for Tk in T_grid:
        eq = {"type": "eq", "fun": lambda x, Tk=Tk: np.array([x.sum() - Tk]),
              "jac": lambda x: np.ones((1, n))}
        candidates = [np.full(n, Tk / n)]
        if prev is not None:
            candidates.insert(0, prev * Tk / prev.sum())
        best = None
        for x0 in candidates:
            res = _slsqp(problem, np.clip(x0, lo, hi), [(lo, hi)] * n, [eq])
            x = np.clip(res.x, lo, hi)
            h = _feasible_within(case, x, hi)
            if h is None:
                tried.append(x)
                continue
            J = float(problem.cost(obj.terms(h[None]), h[None])[0])
            if best is None or J < best[1]:
                best = (h, J)
        if best is None:
            continue
        prev = best[0]
        out_T.append(float(best[0].sum()))
        out_J.append(best[1])
        out_h.append(best[0].tolist())
    if not out_T:
        raise _infeasible(case, obj.weights, tried)
    return ParetoFront(total_time=np.array(out_T), mean_jerk_squared=np.array(out_J),
                       intervals=np.array(out_h), wall_time_s=time.perf_counter() - t0)
