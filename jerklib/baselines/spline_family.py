"""Deterministic baselines inside the spline family: the exact optimum of Eq. (1), the minimum
time, and the time-jerk Pareto front (SLSQP with exact gradients, ``jerklib.gradient_planner``).

The objective of Eq. (1) is smooth in the intervals away from switches of the arg-max, and the
problem has only n variables, so a gradient method with the exact per-segment maxima (and
position extrema) as inequality constraints finds its optimum quickly. Gradients and
constraint Jacobians are exact (implicit differentiation through the spline's system). Every
solution is made exactly feasible afterwards by ``make_feasible`` (uniform time scaling), so the
figures reported come from trajectories that satisfy every limit under the exact check, and
every reported timing lies within ``interval_bounds``: when no start ends there feasible, the
limits cannot be met within the bounds (as far as SLSQP can tell) and ``InfeasibleError`` names
the binding limit in the words of ``jerklib.planning.PlanResult.infeasibility_message``, as
``jerklib plan`` does.

TOPP-RA and Ruckig, which leave the spline family, are in ``jerklib.baselines.external``.
"""

import time
from contextlib import suppress
from types import SimpleNamespace

import numpy as np

from jerklib import gradient_planner
from jerklib.baselines.summary import BaselineSummary, ParetoFront
from jerklib.case import Case, ObjectiveSettings
from jerklib.errors import InfeasibleError
from jerklib.evaluation import evaluate
from jerklib.free_states import check_duration
from jerklib.gradient_planner import ConstrainedProblem, solve
from jerklib.objective import TimeJerkObjective
from jerklib.planning import PlanResult, make_feasible, plan_slsqp

__all__ = ["METHODS", "check_duration", "front_end", "min_jerk_at", "min_time", "pareto_front",
           "plan_duration", "reference_optimum", "reference_summary", "spline_summary"]

METHODS = {
    "reference_optimum": "exact optimum of Eq. (1): multi-start SLSQP, exact gradients, exact "
                         "maxima as constraints",
    "min_time": "minimum total time in the quintic B-spline family: SLSQP, exact gradients, "
                "every limit held",
    "paper_table10": "the paper's printed Table 10 intervals, evaluated exactly",
    "min_jerk_at": "minimum mean squared jerk at the requested total time: SLSQP, exact "
                   "gradients, every limit held",
}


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


def _best_solution(case: Case, problem: ConstrainedProblem, starts, hi: float, tried: list,
                   rank) -> tuple[tuple | None, int]:
    """SLSQP on ``problem`` from each of ``starts`` (shape (n,) each), each solution made exactly
    feasible by ``make_feasible``; the one ``rank`` (of the timing) puts lowest, as ``(rank, h,
    x)`` with ``x`` SLSQP's point before stretching, or None when none ends feasible within
    ``hi``. Points that do not are appended to ``tried``. Also returns SLSQP's iterations."""
    best, iterations = None, 0
    for x0 in starts:
        res = solve(problem, x0)
        iterations += res.nit
        h = _feasible_within(case, res.x, hi)
        if h is None:
            tried.append(res.x)
        elif best is None or rank(h) < best[0]:  # rank twice: a sum, or a cached value
            best = (rank(h), h, res.x)
    return best, iterations


def _infeasible(case: Case, objective: ObjectiveSettings, candidates) -> InfeasibleError:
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
    """The figures every baseline reports, from the exact evaluation of ``intervals``; the
    exact ``max_<kind>_utilization`` (max over joints of max / limit, each limit of the case)
    and ``violations`` join ``details``, as the external baselines report them."""
    ev = evaluate(case, intervals)
    return BaselineSummary.from_evaluation(ev, method, wall_time_s, objective, ev.intervals,
                                           details=details)


def reference_optimum(case: Case, objective: ObjectiveSettings | None = None,
                      starts: int | None = None, seed: int = 0) -> BaselineSummary:
    """The exact constrained optimum of Eq. (1): multi-start SLSQP with exact gradients
    (``jerklib.planning.plan_slsqp``), then ``make_feasible``.

    ``starts`` defaults to ``jerklib.gradient_planner.default_starts(n)``. Returns a
    ``BaselineSummary`` with ``objective`` (Eq. (1) value, penalty 0) and ``details``
    ``starts``, ``converged`` (how many starts SLSQP reported successful) and ``iterations``.
    Its intervals lie within ``interval_bounds``.

    Raises
    ------
    InfeasibleError
        No start ends feasible within ``interval_bounds``; the message names the binding limit.
    """
    return reference_summary(case, plan_slsqp(case, objective, starts=starts, seed=seed))


def reference_summary(case: Case, r: PlanResult, **details) -> BaselineSummary:
    """An SLSQP plan (``plan_slsqp``) as ``reference_optimum``'s summary, ``details`` last
    (``InfeasibleError`` for a plan that is not feasible)."""
    if not r.feasible:
        raise InfeasibleError(r.infeasibility_message())
    return spline_summary(case, r.evaluation.intervals, r.wall_time_s,
                          METHODS["reference_optimum"], objective=r.objective_value,
                          starts=r.optimizer.params["starts"],
                          converged=r.optimizer.params["converged"],
                          iterations=int(r.optimizer.nit), **details)


def min_time(case: Case, objective: ObjectiveSettings | None = None,
             starts: int | None = None, seed: int = 0) -> BaselineSummary:
    """The shortest total time with every limit held, within this spline family and
    ``interval_bounds`` (``InfeasibleError`` as in ``reference_optimum`` when no start ends
    feasible there). Each start is first brought near the limits segment by segment, and on a
    long path to the minimum time of overlapping windows
    (``jerklib.gradient_planner.min_time_start``); ``iterations`` counts the windows' too."""
    t0 = time.perf_counter()
    weights = objective or case.objective
    lo, hi = weights.interval_bounds
    problem = ConstrainedProblem(case, weights, cost="time")
    count = starts or gradient_planner.default_starts(case.n_intervals)
    tried = [np.full(case.n_intervals, hi)]
    prepared = [gradient_planner.min_time_start(case, weights, x0) for x0 in
                gradient_planner.starts(case, weights, count, np.random.default_rng(seed))]
    best, iterations = _best_solution(case, problem, [h for h, _ in prepared], hi, tried, np.sum)
    if best is None:
        raise _infeasible(case, weights, tried)
    return spline_summary(case, best[1], time.perf_counter() - t0, METHODS["min_time"],
                          starts=count, iterations=iterations + sum(k for _, k in prepared))


def _min_jerk_point(case: Case, weights: ObjectiveSettings, T: float, candidates,
                    tried: list):
    """The minimum-jerk timing with total time ``T``: SLSQP from each of ``candidates``
    (shape (n,) each) subject to sum(t_i) = T and every limit, each result made exactly
    feasible by ``make_feasible`` (which may stretch it beyond ``T``).

    The one solve of ``pareto_front`` (per grid point) and ``plan_duration``.

    Returns
    -------
    (J, h, x) or None
        The mean squared jerk of the best feasible timing ``h`` within the bounds, ``h``, and
        SLSQP's point before stretching; None when no start ends feasible within the bounds.
        Points that do not are appended to ``tried``.
    """
    lo, hi = weights.interval_bounds
    problem = ConstrainedProblem(case, weights, cost="jerk", total_time=T)
    return _best_solution(case, problem, (np.clip(x0, lo, hi) for x0 in candidates), hi, tried,
                          lambda h: float(problem.value(h)))[0]


# ``plan_duration``'s timing sums to the requested T within this relative tolerance (in practice
# a few ulps); one that must be stretched further to meet the limits means T is below the
# minimum time
DURATION_RTOL = 1e-9


def plan_duration(case: Case, T: float,
                  objective: ObjectiveSettings | None = None) -> PlanResult:
    """The minimum-jerk timing with total time ``T``: the Pareto front's point at ``T``.

    Minimizes sum_j integral q_j'''^2 dt / T subject to sum(t_i) = T, every limit and
    ``interval_bounds``, by SLSQP from uniform intervals. The timing returned sums to ``T``
    (within ``DURATION_RTOL``) and meets every limit under the exact check; when ``T`` is below
    the minimum time, the result is marked infeasible (``feasible`` False) and holds the timing
    of total ``T`` closest to feasible, whose binding limit ``infeasibility_message`` names.

    Returns
    -------
    PlanResult
        ``optimizer`` None, ``requested_duration`` ``T``; ``objective_value`` and ``terms``
        are Eq. (1) at the timing, under ``objective`` (default: the case's).

    Raises
    ------
    InputError
        ``T`` not a finite positive number, or outside ``interval_bounds`` x n.
    """
    t0 = time.perf_counter()
    obj = TimeJerkObjective(case, objective)
    T = check_duration(case, T, obj.weights)
    lo, hi = obj.weights.interval_bounds
    n = case.n_intervals
    tried: list = []
    best = _min_jerk_point(case, obj.weights, T, [np.full(n, T / n)], tried)
    h, scale, t_min = None, 1.0, None
    if best is not None:
        hb = best[1]
        if abs(hb.sum() - T) <= DURATION_RTOL * T:
            h2 = hb * (T / hb.sum())  # undo a stretch of a few ulps, if the limits still hold
            h = h2 if _within(h2, hi) and evaluate(case, h2).feasible else hb
            scale = float(h.sum() / T)
        else:
            tried.append(best[2])
    if h is None:  # below the minimum time: the timing of total T closest to feasible
        scaled = [x * (T / x.sum()) for x in [*tried, np.full(n, T / n)]]
        ok = [x for x in scaled if _within(x, hi) and x.min() >= lo * (1 - 1e-12)]
        h = min((evaluate(case, x) for x in ok), key=lambda e: e.binding()[2]).intervals
        with suppress(InfeasibleError):  # for the message; none: no timing within the bounds
            t_min = min_time(case, obj.weights).total_time
    wall = time.perf_counter() - t0
    return PlanResult.at(obj, h, settings=case.optimizer, params={}, optimizer=None,
                         repair_scale=scale, within_bounds=True, wall_time_s=wall,
                         requested_duration=T, minimum_time=t_min)


def min_jerk_at(case: Case, T: float,
                objective: ObjectiveSettings | None = None) -> BaselineSummary:
    """The Pareto front's point at total time ``T`` as a summary (see ``plan_duration``).

    Raises
    ------
    InputError
        As ``plan_duration``.
    InfeasibleError
        ``T`` is below the minimum time; the message names the binding limit.
    """
    r = plan_duration(case, T, objective)
    if not r.feasible:
        raise InfeasibleError(r.infeasibility_message())
    return spline_summary(case, r.evaluation.intervals, r.wall_time_s, METHODS["min_jerk_at"],
                          objective=r.objective_value, requested_duration=r.requested_duration)


def front_end(case: Case, t_min: float) -> float:
    """A front's far end by default, s: the reference timing's total (30 s without one), at
    least twice the minimum time ``t_min``."""
    ref = case.reference_intervals
    return max(float(ref.sum()) if ref is not None else 30.0, 2 * t_min)


def pareto_front(case: Case, points: int = 25, t_max: float | None = None,
                 objective: ObjectiveSettings | None = None, t_min: float | None = None,
                 start=None) -> ParetoFront:
    """Time against mean squared jerk: an epsilon-constraint sweep on T with SLSQP.

    For each total time T_k from the minimum time to ``t_max`` (default: the reference timing's
    total, else 30 s, and at least twice the minimum time; never beyond the interval bounds
    allow) it minimizes sum_j integral q_j'''^2 dt / T subject to sum(t_i) = T_k and
    every limit, starting from the previous point's timing scaled to T_k (from uniform
    intervals where that start ends infeasible). The first point is ``start``, the minimum-time
    timing (shape (n,)), itself: at T = t_min it is the feasible timing (were there several
    minimum-time timings, the one found is taken, not the least jerky of them). ``t_min`` and
    ``start`` default to ``min_time(case, objective)``.
    The paper names multi-objective optimization as its future work. Points whose timing
    would leave ``interval_bounds`` are left out.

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
    if t_min is None:  # callers that have min_time(case, objective) pass it
        fastest = min_time(case, objective)
        t_min, start = fastest.total_time, fastest.intervals
    t_max = max(min(front_end(case, t_min) if t_max is None else t_max, hi * n), t_min)
    front, tried = [], [np.full(n, hi)]  # front: (T, J, timing) of each point kept
    prev = None if start is None else np.asarray(start, dtype=float)
    for k, Tk in enumerate(np.linspace(t_min, t_max, points)):
        best = None
        if k == 0 and prev is not None and abs(prev.sum() - Tk) <= DURATION_RTOL * Tk:
            # at the minimum time the minimum-time timing is the feasible point (SLSQP, started
            # there, spends its iterations on a vertex where every limit is active)
            h = _feasible_within(case, prev, hi)
            if h is not None:
                best = (float(ConstrainedProblem(case, obj.weights, cost="jerk").value(h)), h,
                        h)
        if best is None and prev is not None:  # continue from the previous point
            best = _min_jerk_point(case, obj.weights, Tk, [prev * Tk / prev.sum()], tried)
        if best is None:
            best = _min_jerk_point(case, obj.weights, Tk, [np.full(n, Tk / n)], tried)
        if best is None:
            continue
        J, prev, _ = best
        front.append((float(prev.sum()), J, prev))
    if not front:
        raise _infeasible(case, obj.weights, tried)
    T, J, h = (np.array(x) for x in zip(*front, strict=True))
    return ParetoFront(total_time=T, mean_jerk_squared=J, intervals=h,
                       wall_time_s=time.perf_counter() - t0)
