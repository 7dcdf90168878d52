"""Baselines that a plan is compared with, and ``run_baselines``, which computes all of them.

- ``spline_family``: the exact optimum of Eq. (1), the minimum time and the Pareto front inside
  the quintic B-spline family (SLSQP with exact gradients on the exact maxima).
- ``external``: TOPP-RA (velocity and acceleration limits along the plan's own path, and the
  unoptimized one) and Ruckig (jerk-limited): stopping at every via point (``ruckig_stops``),
  through the via points with the plan's via-point states (``ruckig_via_states``), with those
  scaled by the factor that gives the shortest duration (``ruckig_via_states_scaled``), and
  with every via-point state optimized for the shortest duration
  (``ruckig_optimized_states``).
- ``free_states_min_time``: the minimum time of the second family, ``jerklib.free_states``
  (free via-point states, m quintic pieces per interval), from the C4 spline's minimum time,
  polished, and from Ruckig's optimized states where that ends shorter (Ruckig starts from
  its states in turn); its Pareto front sits beside the C4 spline's
  (``free_states_pareto_front``); both only up to ``FREE_STATES_MAX_VARIABLES`` variables and
  without torque limits (absent otherwise).
- ``summary``: the one result type they all return.

A baseline that fails does not stop the others or the plan: ``run_baselines`` records a
``BaselineFailure`` with the reason in its place.
"""

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

import numpy as np

from jerklib.baselines.summary import BaselineFailure, BaselineSummary, ParetoFront, relative_gap
from jerklib.case import Case
from jerklib.errors import InfeasibleError
from jerklib.planning import PlanResult

__all__ = ["BaselineFailure", "BaselineSummary", "Baselines", "ParetoFront", "free_states_front",
           "free_states_min_time", "run_baselines"]

# the keys of ``Baselines.entries`` (and of baselines.json), in this order when present
ORDER = ("reference_optimum", "min_time", "toppra", "toppra_unoptimized_path", "ruckig_stops",
         "ruckig_via_states", "ruckig_via_states_scaled", "ruckig_optimized_states",
         "free_states_min_time", "paper_table10")


@dataclass(frozen=True, eq=False)
class Baselines:
    """Every baseline of one plan.

    Attributes
    ----------
    entries : mapping of str to BaselineSummary or BaselineFailure
        Keys from ``ORDER``; ``reference_optimum`` carries ``details["gap_percent"]``, the
        plan's objective above the exact optimum in percent, or None with the reason in
        ``details["gap_note"]`` when the optimum's objective is 0 (``relative_gap``).
    pareto : ParetoFront, BaselineFailure or None
    free_states_pareto : ParetoFront, BaselineFailure or None
        The free_states family's front (``intervals`` are its via-point intervals).
    """

    entries: Mapping[str, BaselineSummary | BaselineFailure]
    pareto: ParetoFront | BaselineFailure | None = None
    free_states_pareto: ParetoFront | BaselineFailure | None = None

    def get(self, key: str) -> BaselineSummary | None:
        """The summary under ``key``, or None when it is absent or failed."""
        entry = self.entries.get(key)
        return entry if isinstance(entry, BaselineSummary) else None

    @property
    def front(self) -> ParetoFront | None:
        return self.pareto if isinstance(self.pareto, ParetoFront) else None

    @property
    def free_front(self) -> ParetoFront | None:
        return self.free_states_pareto if isinstance(self.free_states_pareto, ParetoFront) \
            else None

    @property
    def _by_key(self) -> dict:
        """The entries, then the fronts that are not None, under their baselines.json keys."""
        fronts = {"pareto_front": self.pareto, "free_states_pareto_front": self.free_states_pareto}
        return {**self.entries, **{k: v for k, v in fronts.items() if v is not None}}

    @property
    def failures(self) -> dict[str, str]:
        """``{key: reason}`` of the baselines that failed (not of those skipped)."""
        return {k: v.error for k, v in self._by_key.items()
                if isinstance(v, BaselineFailure) and not v.skipped}

    def to_dict(self) -> dict:
        """The ``baselines.json`` document."""
        out = {k: v.to_dict() for k, v in self._by_key.items()}
        fastest = self.get("free_states_min_time")
        if fastest is not None and self.free_front is not None:
            out["free_states_pareto_front"].update(
                pieces_per_interval=fastest.details["pieces_per_interval"],
                intervals_note="time between via points (the family has m pieces each)")
        return out


# free_states_min_time and its front are computed only up to this many variables (the paper's
# case: 148; about 12 intervals of 6 joints): beyond, SLSQP takes tens of seconds to minutes
FREE_STATES_MAX_VARIABLES = 400


def _attempt(method: str, compute: Callable):
    try:
        return compute()
    except Exception as exc:  # a failed baseline is reported, never fatal
        return BaselineFailure(method=method, error=f"{type(exc).__name__}: {exc}".strip())


def free_states_min_time(case: Case, objective, min_time, ruckig, best=None) -> tuple:
    """``free_states_min_time``: ``(entry, result)``, the entry a summary or a
    ``BaselineFailure`` and ``result`` the ``jerklib.free_states.FreeStatesResult`` (None where
    it failed or is skipped: more than ``FREE_STATES_MAX_VARIABLES`` variables, or torque limits,
    which the family has no model for).

    Started from the C4 spline's minimum time (``min_time``, an entry) and from Ruckig's
    optimized via-point states (``ruckig``, an entry; its segment durations clipped into
    ``interval_bounds``), each left out when None or failed, and
    from the family's default start when both are; ``best``, an earlier result or None, stays
    unless a start ends shorter. The shortest end is polished (``free_states.polished``, until a
    round gains at most 1e-6). The summary has the exact figures, ``intervals`` None (its timing
    is not a C4 spline's), the pieces and the starts of every run in ``details``, the motion
    sampled at 1 kHz.
    """
    from jerklib import free_states as fs

    pieces = fs.DEFAULT_PIECES
    method = (f"free_states (free via-point states, {pieces} quintic pieces per interval): "
              "minimum total time, SLSQP with exact gradients, every limit held")
    variables = fs.variable_count(case, pieces)
    if variables > FREE_STATES_MAX_VARIABLES:
        return BaselineFailure(method, f"{variables:,} variables, above the "
                               f"{FREE_STATES_MAX_VARIABLES:,} of a baseline (SLSQP's dense "
                               "subproblem)", skipped=True), None
    if case.limits.torque is not None:
        return BaselineFailure(method, "the family has no torque model, and the case has "
                               "torque limits", skipped=True), None

    def compute() -> tuple:
        starts = []
        if isinstance(min_time, BaselineSummary):
            starts.append(("C4 spline minimum time",
                           fs.from_spline(case, min_time.intervals, pieces)))
        if isinstance(ruckig, BaselineSummary):
            d = ruckig.details  # its segment durations are 0 where the path stands still
            starts.append(("Ruckig optimized states", fs.from_states(case, np.clip(
                d["segment_durations"], *objective.interval_bounds), d["via_velocities"],
                d["via_accelerations"], pieces, ruckig.motion)))
        r = None
        if starts or best is None:
            try:
                r = fs.min_time(case, pieces, starts or None, objective)  # None: its own start
            except InfeasibleError:
                if best is None:
                    raise
        if r is not None and (best is None or r.total_time < best.total_time):
            r = fs.polished(case, r, objective)
        if best is not None:  # the shorter, with the record of both
            runs = [best] + ([] if r is None else [r])
            r = replace(min(runs, key=lambda x: x.total_time),
                        starts=[s for x in runs for s in x.starts],
                        wall_time_s=sum(x.wall_time_s for x in runs))
        ev = r.evaluation
        return BaselineSummary.from_evaluation(
            ev, method, r.wall_time_s, objective=r.objective, motion=ev.trajectory.sample(1000.0),
            details={"intervals_between_via_points": ev.intervals.tolist(),
                     "via_velocities": r.states.via_velocities.tolist(),
                     "via_accelerations": r.states.via_accelerations.tolist(), **r.to_dict()}), r

    return (out, None) if isinstance(out := _attempt(method, compute), BaselineFailure) else out


def free_states_front(case: Case, objective, fastest, min_time, front):
    """The free_states Pareto front (a ``ParetoFront``, or a ``BaselineFailure``) from
    ``fastest``, ``free_states_min_time``'s result, to the case's unoptimized total time (30 s
    without one) or twice the minimum time, whichever is longer, with the C4 spline's minimum
    time (``min_time``, an entry) among its points and the C4 spline's front (``front``) as
    starts."""
    from jerklib import free_states as fs
    from jerklib.baselines.spline_family import front_end

    def compute():
        t_min = (min_time.total_time,) if isinstance(min_time, BaselineSummary) else ()
        spline = (front.total_time, front.intervals) if isinstance(front, ParetoFront) \
            else None
        t0 = time.perf_counter()
        points = fs.pareto_front(case, fastest, front_end(case, fastest.total_time),
                                 objective=objective, extra_times=t_min, spline_front=spline)
        return ParetoFront(total_time=np.array([r.total_time for r in points]),
                           mean_jerk_squared=np.array([r.mean_jerk_squared for r in points]),
                           intervals=np.array([r.states.intervals for r in points]),
                           wall_time_s=time.perf_counter() - t0)

    return _attempt("free_states Pareto front", compute)


def _reference(case: Case, result: PlanResult) -> BaselineSummary:
    """``reference_optimum`` with the plan's gap to it in ``details``."""
    from jerklib.baselines.spline_family import reference_optimum, reference_summary

    if result.algorithm == "slsqp" and result.settings.seed == 0 and result.feasible \
            and result.free_states is None:
        # the plan is reference_optimum(case, weights) itself: same solver and starts
        ref = reference_summary(case, result, same_as_plan=True)
    else:
        ref = reference_optimum(case, result.weights)
    gap, note = relative_gap(result.objective_value, ref.objective)
    extra = {"gap_percent": gap} if note is None else {"gap_percent": None, "gap_note": note}
    return replace(ref, details={**ref.details, **extra})


def _ruckig(case: Case, h, states: str, min_time, free) -> dict:
    """The four Ruckig entries through the via points of ``case``; ``h`` the plan's intervals,
    ``states`` what its via-point states are, ``min_time`` the ``min_time`` entry and ``free``
    the free_states minimum time's result (or None): ``ruckig_optimized_states`` starts from
    the via-point states of each (the shortest end wins)."""
    from jerklib.baselines import external as ex

    out = {"ruckig_stops": _attempt("Ruckig, stopping at every via point",
                                    lambda: ex.ruckig_baseline(case)),
           "ruckig_via_states": _attempt(f"Ruckig with {states}",
                                         lambda: ex.ruckig_via_states(case, h)),
           "ruckig_via_states_scaled": _attempt(f"Ruckig with {states}, scaled",
                                                lambda: ex.ruckig_scaled_states(case, h))}

    def optimized_states():
        starts = {"plan": ex.via_point_states(case, h)}
        scaled = out["ruckig_via_states_scaled"]
        if isinstance(scaled, BaselineSummary):
            starts["plan, scaled"] = ex.scaled_states(starts["plan"], scaled.details["state_scale"])
        if isinstance(min_time, BaselineSummary):
            starts["C4 spline minimum time"] = ex.via_point_states(case, min_time.intervals)
        if free is not None:
            starts["free_states minimum time"] = (free.states.via_velocities,
                                                  free.states.via_accelerations)
        return ex.ruckig_optimized_states(case, starts)

    out["ruckig_optimized_states"] = _attempt("Ruckig with optimized via-point states",
                                              optimized_states)
    return out


def _table10(case: Case, weights) -> BaselineSummary:
    """The paper's Table 10 timing evaluated on its own case."""
    from jerklib import paper
    from jerklib.baselines.spline_family import METHODS, spline_summary
    from jerklib.objective import TimeJerkObjective

    t = paper.TABLE10_AFTER
    f = float(TimeJerkObjective(case, weights)(t[None])[0])
    return spline_summary(case, t, 0.0, METHODS["paper_table10"], objective=f,
                          printed_total_time=paper.TABLE10_TOTAL_PRINTED)


def run_baselines(case: Case, result: PlanResult) -> Baselines:
    """Compute every baseline for ``result`` (a plan of ``case``), each isolated from the others
    (a failure is recorded as a ``BaselineFailure``), in this process, one after another.

    TOPP-RA retimes the plan's own geometric path (``toppra``: the spline at the plan's
    intervals, the path the plan executes) and, labelled, the unoptimized one when the case has
    ``reference_intervals`` (``toppra_unoptimized_path``); the paper's Table 10 is evaluated
    only on the paper's own case.
    """
    from jerklib import paper
    from jerklib.baselines import external
    from jerklib.baselines.spline_family import METHODS, min_time, pareto_front

    weights, h = result.weights, result.evaluation.intervals
    entries = {"reference_optimum": _attempt(METHODS["reference_optimum"],
                                             lambda: _reference(case, result)),
               "min_time": _attempt(METHODS["min_time"], lambda: min_time(case, weights))}
    fastest = entries["min_time"]
    t_min, start = (fastest.total_time, fastest.intervals) \
        if isinstance(fastest, BaselineSummary) else (None, None)
    front = _attempt("Pareto front", lambda: pareto_front(case, objective=weights, t_min=t_min,
                                                          start=start))
    # a free_states plan's path is not a C4 spline's: TOPP-RA and Ruckig's via-point states then
    # come from the C4 spline at the plan's intervals, and say so
    spline = result.free_states is None
    on = "the plan's path" if spline else "the C4 spline at the plan's intervals"
    entries["toppra"] = _attempt(f"TOPP-RA on {on}", lambda: external.toppra_baseline(case, h))
    if case.reference_intervals is not None:
        entries["toppra_unoptimized_path"] = _attempt(
            "TOPP-RA on the unoptimized path", lambda: external.toppra_baseline(case))
    states = "the plan's via-point states" if spline \
        else "the C4 spline's via-point states at the plan's intervals"
    # free_states from the C4 spline's minimum time, then Ruckig from every via-point state
    # set (that one's included), then free_states from Ruckig's states where that ends shorter
    _, free = free_states_min_time(case, weights, fastest, None)
    entries.update(_ruckig(case, h, states, fastest, free))
    entries["free_states_min_time"], free = free_states_min_time(
        case, weights, None, entries["ruckig_optimized_states"], best=free)
    if paper.is_paper_case(case):
        entries["paper_table10"] = _attempt(METHODS["paper_table10"],
                                            lambda: _table10(case, weights))
    free_front = None if free is None else free_states_front(case, weights, free, fastest, front)
    return Baselines(entries={k: entries[k] for k in ORDER if k in entries}, pareto=front,
                     free_states_pareto=free_front)
