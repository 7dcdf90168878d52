"""The gradient planner: ``jerklib.gradient_planner`` (exact gradients and Jacobians, SLSQP with a
working set) and ``plan_slsqp`` / ``plan(polish=True)``."""

import time
import warnings
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize as scipy_minimize

import jerklib
from jerklib import gradient_planner
from jerklib.baselines.spline_family import min_time
from jerklib.case import Case
from jerklib.evaluation import evaluate
from jerklib.limits import Limits
from jerklib.planning import plan, plan_slsqp, settings_with


def random_case(via: int, joints: int = 6, seed: int = 0, position: bool = False) -> Case:
    """A random smooth path with the paper's limits (first ``joints`` joints)."""
    paper = jerklib.example_case("paper")
    rng = np.random.default_rng(seed)
    P = np.vstack([np.zeros(joints), np.cumsum(rng.normal(0, 8, (via - 1, joints)), axis=0)])
    lim = paper.limits
    ranges = None
    if position:
        ranges = np.stack([P.min(axis=0) - 40.0, P.max(axis=0) + 40.0], axis=1)
    limits = Limits(velocity=lim.velocity[:joints], acceleration=lim.acceleration[:joints],
                    jerk=lim.jerk[:joints], position=ranges)
    return Case(name=f"{via} via points", via_points=P, boundary={}, limits=limits)


def _central(fun, x, rel=1e-6):
    """Central, forward and backward differences of ``fun`` (values of shape (R,)) at ``x``:
    each (R, n)."""
    f0 = np.atleast_1d(fun(x))
    cols = []
    for i in range(x.size):
        e = rel * x[i]
        xp, xm = x.copy(), x.copy()
        xp[i] += e
        xm[i] -= e
        fp, fm = np.atleast_1d(fun(xp)), np.atleast_1d(fun(xm))
        cols.append(((fp - fm) / (2 * e), (fp - f0) / e, (f0 - fm) / e))
    return [np.stack([c[k] for c in cols], axis=-1) for k in range(3)]


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10**6), via=st.integers(3, 9), joints=st.integers(1, 4),
       cost=st.sampled_from(gradient_planner.COSTS), position=st.booleans())
def test_gradients_and_jacobians_match_finite_differences(seed, via, joints, cost, position):
    case = random_case(via, joints, seed, position)
    problem = gradient_planner.ConstrainedProblem(case, cost=cost)
    x = np.random.default_rng(seed).uniform(0.5, 4.0, via - 1)
    g = problem.gradient(x)
    c, f, b = _central(lambda y: gradient_planner.ConstrainedProblem(case, cost=cost).value(y), x)
    np.testing.assert_allclose(g, c[0], rtol=1e-5, atol=1e-7 * np.abs(g).max())
    J = problem.utilization_jacobian(x)
    c, f, b = _central(lambda y: gradient_planner.ConstrainedProblem(case, cost=cost)
                       .utilization(y), x)
    smooth = np.abs(f - b) <= 1e-4 * (np.abs(c) + 1e-3)  # no arg-max switch within the step
    assert smooth.mean() > 0.9
    np.testing.assert_allclose(J[smooth], c[smooth], rtol=1e-4, atol=1e-6)


def _independent_optimum(case):
    """Eq. (1) without penalty, minimized by SLSQP with scipy's own finite differences and the
    overall maxima (``Interpolator.metrics``) as constraints: an oracle sharing no gradient
    code with ``jerklib.gradient_planner``."""
    interp = case.interpolator()
    w = case.objective
    lim = case.limits.stacked()

    def cost(h):
        m = interp.metrics(h)
        return w.k_t * case.n_joints * m.total_time \
            + w.elastic * w.k_j * m.jerk_squared_integral.sum() / m.total_time

    def cons(h):
        m = interp.metrics(h)
        return 1 - np.concatenate([m.max_velocity / lim[0], m.max_acceleration / lim[1],
                                   m.max_jerk / lim[2]])

    best = None
    for x0 in (np.full(case.n_intervals, 6.0), np.full(case.n_intervals, 3.0)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = scipy_minimize(cost, x0, method="SLSQP", bounds=[w.interval_bounds] * x0.size,
                               constraints=[{"type": "ineq", "fun": cons}],
                               options={"maxiter": 500, "ftol": 1e-13})
        if cons(r.x).min() > -1e-7 and (best is None or r.fun < best):
            best = r.fun
    return best


def test_slsqp_plan_is_the_optimum_of_the_paper_case(case):
    result = plan_slsqp(case)
    assert result.feasible and result.optimizer.algorithm == "slsqp"
    assert result.repair_scale < 1 + 1e-8
    assert result.terms["penalty"] == 0
    oracle = _independent_optimum(case)
    assert abs(result.objective_value - oracle) <= 1e-7 * oracle
    h = result.optimizer.history
    assert h.size == result.optimizer.nit and np.all(np.diff(h) <= 0)
    assert result.optimizer.params == {"starts": 4, "converged": 4}
    d = result.to_dict()
    assert d["algorithm"] == "slsqp" and d["evaluations"] == result.optimizer.nfev


def test_slsqp_is_reproducible_and_the_case_file_selects_it(case):
    a = plan_slsqp(case, seed=3)
    b = plan(settings_with(case, algorithm="slsqp", seed=3))
    np.testing.assert_array_equal(a.evaluation.intervals, b.evaluation.intervals)


def test_position_limits_are_constraints(case):
    free = plan_slsqp(case)
    ev = free.evaluation
    j = int(np.argmax(ev.position_swing))  # the joint swinging furthest beyond its via points
    assert ev.position_swing[j] > 0.5
    P = case.via_points[:, j]
    over_hi, over_lo = ev.max_position[j] - P.max(), P.min() - ev.min_position[j]
    ranges = np.stack([np.full(6, -400.0), np.full(6, 400.0)], axis=1)
    if over_hi >= over_lo:
        ranges[j, 1] = ev.max_position[j] - 0.3 * over_hi
    else:
        ranges[j, 0] = ev.min_position[j] + 0.3 * over_lo
    limited = replace(case, limits=replace(case.limits, position=ranges))
    assert not evaluate(limited, ev.intervals).feasible  # the free optimum leaves the range
    r = plan_slsqp(limited)
    assert r.feasible
    util = r.evaluation.utilization["position"]
    assert util.max() <= 1 and util[j] > 1 - 1e-6  # the position limit is active
    assert r.objective_value >= free.objective_value
    m = min_time(limited)
    assert m.feasible and evaluate(limited, m.intervals).feasible


def test_polish_reports_before_and_after_and_reaches_the_optimum(case, reference):
    weak = settings_with(case, iterations=10, population=10)
    r = plan(weak, polish=True)
    p = r.polish
    assert p["before"]["objective"] > p["after"]["objective"] and p["improved"]
    assert r.objective_value == p["after"]["objective"]
    assert abs(r.objective_value - reference.objective) <= 1e-7 * reference.objective
    assert r.to_dict()["polish"] == p
    plain = plan(weak)
    assert plain.objective_value == p["before"]["objective"]  # polishing changed only the end


def test_polish_and_slsqp_refuse_each_other(case):
    with pytest.raises(jerklib.InputError, match="already the local solver"):
        plan(settings_with(case, algorithm="slsqp"), polish=True)


def test_working_set_gives_the_answer_of_all_rows(monkeypatch):
    case = random_case(41, seed=2)
    problem = gradient_planner.ConstrainedProblem(case)
    assert problem.n_rows > gradient_planner.ALL_ROWS
    x0 = np.full(case.n_intervals, 2.0)
    a = gradient_planner.solve(problem, x0)
    monkeypatch.setattr(gradient_planner, "ALL_ROWS", 10**9)
    b = gradient_planner.solve(gradient_planner.ConstrainedProblem(case), x0)
    assert a.feasible and b.feasible
    assert abs(a.fun - b.fun) <= 1e-6 * b.fun


def test_two_starts_agree_on_a_21_via_point_path():
    case = random_case(21, seed=1)
    problem = gradient_planner.ConstrainedProblem(case)
    x0s = gradient_planner.starts(case, None, 3, np.random.default_rng(5))[1:]
    f = [gradient_planner.solve(problem, x).fun for x in x0s]
    assert abs(f[0] - f[1]) <= 1e-6 * min(f)


def test_one_candidate_uses_the_banded_solve_and_agrees_with_the_batch():
    case = random_case(60, seed=4)
    interp = case.interpolator()
    h = np.random.default_rng(0).uniform(0.5, 3.0, 59)
    one = interp.metrics(h[None])
    two = interp.metrics(np.vstack([h, 2 * h]))[:1]
    for f in ("max_velocity", "max_acceleration", "max_jerk", "jerk_squared_integral"):
        np.testing.assert_allclose(getattr(one, f), getattr(two, f), rtol=1e-10)


def test_metrics_cost_per_via_point_is_linear():
    """Exact metrics of a batch of 30 at 500 via points cost at most 3x per via point what they
    cost at 50 (the block solve is O(n)). CPU time of this process, the two sizes measured in
    turn, best of 9: robust to other processes on the machine."""
    batches = {}
    for via in (50, 500):
        interp = random_case(via, seed=0).interpolator()
        H = np.random.default_rng(1).uniform(0.5, 2.0, (30, via - 1))
        interp.metrics(H)
        batches[via] = (interp, H)
    best = {50: np.inf, 500: np.inf}
    for _ in range(9):
        for via, (interp, H) in batches.items():
            t0 = time.process_time()
            for _ in range(3 if via == 50 else 1):
                interp.metrics(H)
            best[via] = min(best[via], (time.process_time() - t0) / (3 if via == 50 else 1))
    per = {via: t / via for via, t in best.items()}
    assert per[500] <= 3 * per[50], per


def test_band_jacobians_equal_the_dense_ones(monkeypatch):
    """Long paths take each segment's derivatives from a band of nearby intervals
    (``segment_maxima_band_gradients``); they agree with the dense ones to rounding, position
    rows included."""
    case = random_case(130, seed=3, position=True)
    x = np.random.default_rng(2).uniform(0.3, 3.0, case.n_intervals)
    band = gradient_planner.ConstrainedProblem(case)
    Jb = band.utilization_jacobian(x)
    lanes = case.interpolator().segment_maxima_band_gradients(x).columns.shape[1]
    assert lanes < case.n_intervals  # a real band, not every interval
    full = jerklib.spline.Interpolator.segment_maxima_band_gradients  # rtol 0: every interval
    monkeypatch.setattr(jerklib.spline.Interpolator, "segment_maxima_band_gradients",
                        lambda self, h: full(self, h, 0.0))
    dense = gradient_planner.ConstrainedProblem(case)
    Jd = dense.utilization_jacobian(x)
    np.testing.assert_array_equal(band.utilization(x), dense.utilization(x))
    np.testing.assert_allclose(Jb, Jd, rtol=0, atol=1e-11 * np.abs(Jd).max())
    np.testing.assert_allclose(band.gradient(x), dense.gradient(x), rtol=1e-11)


@pytest.mark.parametrize("starts", [0, -1, 1.5, float("nan"), True, "4", 10**9])
def test_slsqp_starts_must_be_a_sensible_count(case, starts):
    with pytest.raises(jerklib.InputError, match="starts"):
        plan_slsqp(case, starts=starts)


def _dense_reference(problem, x0) -> float:
    """SLSQP on every row at once from ``x0``, scaled by ``x0`` (no unconstrained step, no
    working set): the planner's reference."""
    s, f0 = np.asarray(x0, dtype=float), problem.value(x0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = scipy_minimize(
            lambda y: problem.value(y * s) / f0, np.ones(s.size),
            jac=lambda y: problem.gradient(y * s) * s / f0, method="SLSQP",
            bounds=[(b / s_i, B / s_i) for s_i, (b, B) in
                    zip(s, np.broadcast_to(problem.bounds, (s.size, 2)), strict=True)],
            constraints=[{"type": "ineq", "fun": lambda y: 1 - 1e-9 - problem.utilization(y * s),
                          "jac": lambda y: -problem.utilization_jacobian(y * s) * s}],
            options={"maxiter": 1000, "ftol": 1e-12})
    assert problem.utilization(res.x * s).max() <= 1 + 1e-9
    return float(problem.value(res.x * s))


def _tight(case: Case, factor: float) -> Case:
    lim = case.limits
    return replace(case, limits=Limits(velocity=factor * lim.velocity,
                                       acceleration=factor * lim.acceleration,
                                       jerk=factor * lim.jerk))


@pytest.mark.parametrize("case_of", [
    lambda: jerklib.example_case("paper"), lambda: random_case(6, seed=3),
    lambda: random_case(21, seed=4), lambda: random_case(101, seed=5),
    lambda: _tight(random_case(41, seed=6), 0.2)], ids=["paper", "6", "21", "101", "binding"])
def test_the_planner_equals_the_dense_reference(case_of):
    """The unconstrained step, its scaling and the working set change the route, not the
    optimum: the same objective as SLSQP on every row, to 1e-9 relative; on a path whose
    limits bind in many segments too."""
    case = case_of()
    problem = gradient_planner.ConstrainedProblem(case)
    x0 = gradient_planner.starts(case, None, 1, np.random.default_rng(0))[-1]
    result = gradient_planner.solve(problem, x0)
    binding = int((problem.utilization(result.x) > 1 - 1e-6).sum())
    if case.name.startswith("41"):
        assert binding >= 20  # many segments at a limit
    assert result.feasible
    assert result.fun == pytest.approx(_dense_reference(problem, x0), rel=1e-9)


def test_a_long_path_takes_few_slsqp_iterations(monkeypatch):
    """At 201 via points, limits binding in many segments, the planner's SLSQP starts at the
    unconstrained optimum, scaled by the cost's curvature there: a few dozen iterations, where
    SLSQP scaled by its start took hundreds."""
    case = _tight(random_case(201, seed=7), 0.5)
    problem, nit = gradient_planner.ConstrainedProblem(case), []

    def counted(*args, **kwargs):
        res = scipy_minimize(*args, **kwargs)
        nit.append(res.nit if kwargs["method"] == "SLSQP" else 0)
        return res

    monkeypatch.setattr(gradient_planner, "scipy_minimize", counted)
    result = gradient_planner.solve(problem, np.full(case.n_intervals, 2.0))
    assert result.feasible and (problem.utilization(result.x) > 1 - 1e-6).sum() >= 10
    assert sum(nit) <= 40, nit


def test_an_infeasible_case_ends_near_its_limits():
    """Position ranges that no timing meets (at best about 1.03 of the range): the route
    through the unconstrained minimum ends far beyond them (utilization 4.3 from every start),
    so SLSQP from the start itself runs too and the nearer end is kept; the best of four
    starts is within 6 % of the limits, where the code before the unconstrained step reached
    1.11."""
    case = jerklib.example_case("paper")
    lim = case.limits
    ranges = np.array([[0, 200], [-40, 60], [-40, 60], [-90, 90], [-74.7, -23.9], [-60, 90]])
    case = replace(case, limits=Limits(velocity=lim.velocity, acceleration=lim.acceleration,
                                       jerk=lim.jerk, position=ranges))
    problem = gradient_planner.ConstrainedProblem(case)
    ends = [gradient_planner.solve(problem, x0)
            for x0 in gradient_planner.starts(case, None, 4, np.random.default_rng(0))]
    assert not any(r.feasible for r in ends)
    assert min(r.max_utilization for r in ends) <= 1.06


def test_a_long_minimum_time_starts_from_windows():
    """At 141 via points (more than 2 ``WINDOW`` intervals) the minimum time starts from the
    minimum times of overlapping windows: SLSQP on the whole path reaches the T it reaches from
    the stretched start itself, to 1e-9 relative, in a fraction of its iterations; the
    baseline's ``iterations`` count the windows' too."""
    case = random_case(141, seed=8)
    lo, hi = case.objective.interval_bounds
    x0 = np.full(case.n_intervals, (lo + hi) / 2)
    problem = gradient_planner.ConstrainedProblem(case, cost="time")
    direct = gradient_planner.solve(problem, gradient_planner.stretched_per_segment(case, x0))
    start, window_nit = gradient_planner.min_time_start(case, None, x0)
    windowed = gradient_planner.solve(problem, start)
    assert direct.feasible and windowed.feasible and window_nit > 0
    assert windowed.fun == pytest.approx(direct.fun, rel=1e-9)
    assert windowed.nit <= direct.nit / 4, (windowed.nit, direct.nit)
    summary = min_time(case, starts=1)
    assert summary.total_time == pytest.approx(direct.fun, rel=1e-9)
    assert summary.details["iterations"] == window_nit + windowed.nit
