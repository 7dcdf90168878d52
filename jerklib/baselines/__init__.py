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
  (free via-point states, m quintic pieces per interval), warm-started from the C4 spline's
  minimum time and from Ruckig's optimized states; its Pareto front sits beside the C4
  spline's (``free_states_pareto_front``); both only up to ``FREE_STATES_MAX_VARIABLES``
  variables and without torque limits (absent otherwise).
- ``summary``: the one result type they all return.

A baseline that fails does not stop the others or the plan: ``run_baselines`` records a
``BaselineFailure`` with the reason in its place. ``in_background`` gives ``run_baselines`` a
second process for the dearest ones (``jerklib plan`` on two cores or more), with the same
results.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, replace

import numpy as np

from jerklib.baselines.summary import (
    BaselineFailure,
    BaselineSummary,
    ParetoFront,
    relative_gap,
)
from jerklib.case import Case
from jerklib.errors import InfeasibleError
from jerklib.planning import PlanResult

__all__ = ["Background", "BaselineFailure", "BaselineSummary", "Baselines", "ParetoFront",
           "free_states_applies", "free_states_front", "free_states_min_time",
           "free_states_summary",
           "in_background", "independent_baselines", "independent_in_background",
           "run_baselines", "toppra_on_plan"]

ORDER = ("reference_optimum", "min_time", "toppra", "toppra_unoptimized_path", "ruckig_stops",
         "ruckig_via_states", "ruckig_via_states_scaled", "ruckig_optimized_states",
         "free_states_min_time", "paper_table10")
"""Keys of ``Baselines.entries`` (and of ``baselines.json``), in this order when present."""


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
    def failures(self) -> dict[str, str]:
        """``{key: reason}`` of the baselines that failed (not of those skipped)."""
        out = {k: v.error for k, v in self.entries.items()
               if isinstance(v, BaselineFailure) and not v.skipped}
        if isinstance(self.pareto, BaselineFailure):
            out["pareto_front"] = self.pareto.error
        if isinstance(self.free_states_pareto, BaselineFailure):
            out["free_states_pareto_front"] = self.free_states_pareto.error
        return out

    def with_motions(self, keys) -> Baselines:
        """A copy in which only the entries under ``keys`` keep their sampled motions (most
        of the size, several MB: what is sent to a process that draws or records only
        those)."""
        entries = {k: replace(v, motion=None) if k not in keys
                   and isinstance(v, BaselineSummary) and v.motion is not None else v
                   for k, v in self.entries.items()}
        return replace(self, entries=entries)

    def to_dict(self) -> dict:
        """The ``baselines.json`` document."""
        out = {k: v.to_dict() for k, v in self.entries.items()}
        if self.pareto is not None:
            out["pareto_front"] = self.pareto.to_dict()
        if self.free_states_pareto is not None:
            out["free_states_pareto_front"] = {**self.free_states_pareto.to_dict(),
                                               **self._free_front_details}
        return out

    @property
    def _free_front_details(self) -> dict:
        s = self.get("free_states_min_time")
        if s is None or not isinstance(self.free_states_pareto, ParetoFront):
            return {}
        return {"pieces_per_interval": s.details["pieces_per_interval"],
                "intervals_note": "time between via points (the family has m pieces each)"}


FREE_STATES_MAX_VARIABLES = 400
"""``free_states_min_time`` and its front are computed only for cases whose free_states problem
has at most this many variables (the paper's case: 148; about 12 intervals of 6 joints):
SLSQP's dense subproblem makes a larger one take tens of seconds to minutes."""
FREE_STATES_METHOD = ("free_states (free via-point states, {m} quintic pieces per interval): "
                      "minimum total time, SLSQP with exact gradients, every limit held")


def free_states_summary(case: Case, r, method: str) -> BaselineSummary:
    """A ``jerklib.free_states.FreeStatesResult`` as a ``BaselineSummary``: the exact figures,
    ``intervals`` None (its timing is not a C4 spline's), the pieces and states in
    ``details``, the motion sampled at 1 kHz."""
    ev = r.evaluation
    m = ev.metrics
    details = {**{f"max_{kind}_utilization": float(np.max(ev.utilization[kind]))
                  for kind in ("velocity", "acceleration", "jerk")},
               "intervals_between_via_points": ev.intervals.tolist(),
               "via_velocities": r.states.via_velocities.tolist(),
               "via_accelerations": r.states.via_accelerations.tolist(),
               **r.to_dict()}
    return BaselineSummary(
        method=method, total_time=float(m.total_time), max_velocity=m.max_velocity,
        max_acceleration=m.max_acceleration, max_jerk=m.max_jerk,
        mean_jerk_squared=ev.mean_jerk_squared, feasible=ev.feasible,
        wall_time_s=r.wall_time_s, objective=r.objective, details=details,
        motion=ev.trajectory.sample(1000.0))


def _attempt(method: str, compute: Callable):
    try:
        return compute()
    except Exception as exc:  # a failed baseline is reported, never fatal
        return BaselineFailure(method=method, error=f"{type(exc).__name__}: {exc}".strip())


def independent_baselines(case: Case, objective=None) -> tuple:
    """The spline-family baselines that do not depend on a plan: the minimum time, then the
    Pareto front from it, each a summary or a ``BaselineFailure`` (``run_baselines``'
    ``independent``; ``jerklib plan`` computes them in a second process while it plans)."""
    from jerklib.baselines.spline_family import METHODS, min_time, pareto_front

    weights = objective or case.objective
    fastest = _attempt(METHODS["min_time"], lambda: min_time(case, weights))
    t_min, start = (fastest.total_time, fastest.intervals) \
        if isinstance(fastest, BaselineSummary) else (None, None)
    front = _attempt("Pareto front", lambda: pareto_front(case, objective=weights, t_min=t_min,
                                                          start=start))
    return fastest, front


def free_states_applies(case: Case) -> str | None:
    """Why ``free_states_min_time`` and its front are skipped for ``case``, or None when they
    are computed: more than ``FREE_STATES_MAX_VARIABLES`` variables, or torque limits (the
    family has no dynamics model)."""
    from jerklib import free_states as fs

    variables = fs.variable_count(case, fs.DEFAULT_PIECES)
    if variables > FREE_STATES_MAX_VARIABLES:
        return (f"{variables:,} variables, above the {FREE_STATES_MAX_VARIABLES:,} of a "
                "baseline (SLSQP's dense subproblem)")
    if getattr(case.limits, "torque", None) is not None:
        return "the family has no torque model, and the case has torque limits"
    return None


def free_states_min_time(case: Case, objective, min_time, ruckig) -> tuple:
    """``free_states_min_time``: ``(entry, result)``, the entry a summary or a
    ``BaselineFailure`` and ``result`` the ``jerklib.free_states.FreeStatesResult`` (None where
    it failed or is skipped, ``free_states_applies``).

    ``min_time`` and ``ruckig`` are ``run_baselines``' entries ``min_time`` and
    ``ruckig_optimized_states``: it starts from Ruckig's optimized states (the closer start on
    the paper's case) and from the C4 spline's minimum time only when that start is missing or
    ends infeasible (half the cost of running both: docs/performance.md).
    """
    from jerklib import free_states as fs

    pieces = fs.DEFAULT_PIECES
    method = FREE_STATES_METHOD.format(m=pieces)
    skipped = free_states_applies(case)
    if skipped is not None:
        return BaselineFailure(method, skipped, skipped=True), None

    def compute() -> tuple:
        starts = []
        if isinstance(ruckig, BaselineSummary):
            starts.append(("Ruckig optimized states", fs.from_states(
                case, ruckig.details["segment_durations"], ruckig.details["via_velocities"],
                ruckig.details["via_accelerations"], pieces, ruckig.motion)))
        if isinstance(min_time, BaselineSummary):
            starts.append(("C4 spline minimum time",
                           fs.from_spline(case, min_time.intervals, pieces)))
        r, error = None, None
        for start in starts or [None]:
            try:
                r = fs.min_time(case, pieces, None if start is None else [start], objective)
                break
            except InfeasibleError as exc:
                error = exc
        if r is None:
            raise error
        return free_states_summary(case, r, method), r

    out = _attempt(method, compute)
    return (out, None) if isinstance(out, BaselineFailure) else out


def free_states_front(case: Case, objective, fastest, min_time, front,
                      submit: Callable | None = None):
    """The free_states Pareto front (a ``ParetoFront``, or a ``BaselineFailure``) from
    ``fastest``, ``free_states_min_time``'s result, to the case's unoptimized total time (30 s
    without one) or twice the minimum time, whichever is longer, with the C4 spline's minimum
    time (``min_time``, an entry) among its points and the C4 spline's front (``front``) as
    starts. ``submit`` (``Background.submit``) runs half of its points in the second process
    (``jerklib.free_states.pareto_front``); the result is the same."""
    from jerklib import free_states as fs

    def compute():
        t_max = float(case.reference_intervals.sum()) \
            if case.reference_intervals is not None else 30.0
        t_max = max(t_max, 2 * fastest.total_time)
        t_min = (min_time.total_time,) if isinstance(min_time, BaselineSummary) else ()
        spline = (front.total_time, front.intervals) if isinstance(front, ParetoFront) \
            else None
        f = fs.pareto_front(case, fastest, t_max, objective=objective, extra_times=t_min,
                            spline_front=spline, submit=submit)
        return ParetoFront(total_time=f.total_time, mean_jerk_squared=f.mean_jerk_squared,
                           intervals=f.intervals, wall_time_s=f.wall_time_s)

    return _attempt("free_states Pareto front", compute)


def toppra_on_plan(case: Case, intervals, on: str):
    """``run_baselines``' ``toppra`` entry: TOPP-RA on the C4 spline at ``intervals`` (``on``
    says which path that is), a summary or a ``BaselineFailure``; module-level, so that it can
    run in the second process."""
    from jerklib.baselines.external import toppra_baseline

    return _attempt(f"TOPP-RA on {on}", lambda: toppra_baseline(case, intervals))


def run_baselines(case: Case, result: PlanResult,
                  independent: Callable[[], tuple] | None = None,
                  background: Background | None = None,
                  while_waiting: Callable[[Baselines], object] | None = None) -> Baselines:
    """Compute every baseline for ``result`` (a plan of ``case``), each isolated from the others.

    TOPP-RA retimes the plan's own geometric path (``toppra``: the spline at the plan's
    intervals, the path the plan executes) and, labelled, the unoptimized one when the case has
    ``reference_intervals`` (``toppra_unoptimized_path``); the paper's Table 10 is evaluated
    only on the paper's own case. ``independent``, when given, returns what
    ``independent_baselines(case, result.weights)`` returns (computed elsewhere, e.g. in
    another process while the plan ran); otherwise they are computed here.
    ``background`` (``in_background``), when given, runs parts in its second process: TOPP-RA
    on the plan's path while Ruckig's baselines are computed here, and half of the
    free_states front's points.
    ``while_waiting``, when given, is called with every baseline but the free_states ones
    before those are computed (``jerklib plan`` hands its worker the recording and the
    report's joint figures then, made there while the free_states minimum time is computed
    here). The result is the same either way.
    """
    from jerklib import paper
    from jerklib.baselines.external import (
        ruckig_baseline,
        ruckig_optimized_states,
        ruckig_scaled_states,
        ruckig_via_states,
        toppra_baseline,
        via_point_states,
    )
    from jerklib.baselines.spline_family import (
        METHODS,
        reference_optimum,
        spline_summary,
    )
    from jerklib.objective import TimeJerkObjective

    weights = result.weights
    entries: dict = {}

    def reference():
        if result.algorithm == "slsqp" and result.settings.seed == 0 and result.feasible \
                and result.free_states is None:
            # the plan is reference_optimum(case, weights) itself: same solver and starts
            ref = spline_summary(case, result.evaluation.intervals, result.wall_time_s,
                                 METHODS["reference_optimum"], objective=result.objective_value,
                                 starts=result.optimizer.params["starts"],
                                 converged=result.optimizer.params["converged"],
                                 iterations=int(result.optimizer.nit), same_as_plan=True)
        else:
            ref = reference_optimum(case, weights)
        gap, note = relative_gap(result.objective_value, ref.objective)
        extra = {"gap_percent": gap} if note is None else {"gap_percent": None, "gap_note": note}
        return replace(ref, details={**ref.details, **extra})

    entries["reference_optimum"] = _attempt(METHODS["reference_optimum"], reference)
    if independent is None:
        entries["min_time"], front = independent_baselines(case, weights)
    else:
        entries["min_time"], front = independent()
    h = result.evaluation.intervals
    # a free_states plan's path is not a C4 spline's: TOPP-RA and Ruckig's via-point states then
    # come from the C4 spline at the plan's intervals, and say so
    on = "the plan's path" if result.free_states is None \
        else "the C4 spline at the plan's intervals"
    toppra = background.submit(toppra_on_plan, case, h, on) if background is not None \
        else (lambda: toppra_on_plan(case, h, on))
    entries["ruckig_stops"] = _attempt("Ruckig, stopping at every via point",
                                     lambda: ruckig_baseline(case))
    states = "the plan's via-point states" if result.free_states is None \
        else "the C4 spline's via-point states at the plan's intervals"
    entries["ruckig_via_states"] = _attempt(
        f"Ruckig with {states}", lambda: ruckig_via_states(case, h))
    entries["ruckig_via_states_scaled"] = _attempt(
        f"Ruckig with {states}, scaled", lambda: ruckig_scaled_states(case, h))

    def optimized_states():
        starts = [via_point_states(case, h)]
        scaled = entries["ruckig_via_states_scaled"]
        if isinstance(scaled, BaselineSummary):
            c = scaled.details["state_scale"]
            V, A = via_point_states(case, h)
            V[1:-1] *= c
            A[1:-1] *= c
            starts.append((V, A))
        if isinstance(entries["min_time"], BaselineSummary):
            starts.append(via_point_states(case, entries["min_time"].intervals))
        return ruckig_optimized_states(case, starts)

    entries["ruckig_optimized_states"] = _attempt("Ruckig with optimized via-point states",
                                                  optimized_states)
    entries["toppra"] = toppra()
    if case.reference_intervals is not None:
        entries["toppra_unoptimized_path"] = _attempt(
            "TOPP-RA on the unoptimized path", lambda: toppra_baseline(case))
    if paper.is_paper_case(case):
        def table10():
            t = paper.TABLE10_AFTER
            f = float(TimeJerkObjective(case, weights)(t[None])[0])
            return spline_summary(case, t, 0.0, METHODS["paper_table10"], objective=f,
                                  printed_total_time=paper.TABLE10_TOTAL_PRINTED)
        entries["paper_table10"] = _attempt(METHODS["paper_table10"], table10)
    if while_waiting is not None:
        while_waiting(Baselines(entries=_ordered(entries), pareto=front))
    entries["free_states_min_time"], fastest = free_states_min_time(
        case, weights, entries["min_time"], entries["ruckig_optimized_states"])
    free_front = None if fastest is None else free_states_front(
        case, weights, fastest, entries["min_time"], front,
        submit=background.submit if background is not None else None)
    return Baselines(entries=_ordered(entries), pareto=front, free_states_pareto=free_front)


def _ordered(entries: dict) -> dict:
    return {k: entries[k] for k in ORDER if k in entries}


def _background_worker() -> None:
    """Initializer of ``in_background``'s worker: Ctrl-C is the parent's to handle (it stops
    the worker), SIGTERM ends it quietly, and it ends when the parent is gone."""
    import signal

    from jerklib.processes import exit_with_parent

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    exit_with_parent()


class Background:
    """A second process for baselines (``in_background``): ``submit(fn, *args)`` starts
    ``fn(*args)`` there, in submission order, and returns a callable that waits for its result
    and returns it. Where that fails for any reason (the worker died, ``fn`` raised, its
    arguments or result did not pickle), the callable computes ``fn(*args)`` in this process
    instead, so it returns or raises what ``fn(*args)`` does here. ``fn`` must be a
    module-level function."""

    def __init__(self, worker):
        self._worker = worker

    def submit(self, fn: Callable, *args) -> Callable[[], object]:
        wait = self._worker.submit(fn, *args)

        def result():
            ok, value = wait()
            return value if ok else fn(*args)  # computed here: the same result, or error

        return result


@contextmanager
def in_background():
    """Yield a ``Background`` with one worker process (``jerklib.processes.Worker``: on Linux a
    fork of this one, so it starts with the modules imported here). The worker ends with this
    process, and is stopped when the block is left, whether or not its work finished, even
    in the middle of sending a result."""
    from jerklib.processes import Worker

    worker = Worker(initializer=_background_worker)
    try:
        yield Background(worker)
    finally:
        worker.close()


@contextmanager
def independent_in_background(case: Case, objective=None):
    """Start ``independent_baselines(case, objective)`` in a second process; yield a callable
    that waits for its result (``run_baselines``' ``independent``). The worker ends with this
    process, and is stopped when the block is left, whether or not it finished; if it dies,
    the callable computes the baselines here instead."""
    with in_background() as background:
        yield background.submit(independent_baselines, case, objective)
