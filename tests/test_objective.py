import dataclasses

import numpy as np
import pytest
from helpers import TABLE8

from jerklib.baselines.spline_family import min_time, reference_optimum
from jerklib.case import ObjectiveSettings
from jerklib.evaluation import feasibility
from jerklib.objective import TimeJerkObjective
from jerklib.planning import make_feasible
from jerklib.spline import metrics


def test_terms_follow_eq1(case):
    obj = TimeJerkObjective(case)
    t = obj.terms([[6.0] * 5, [1.0] * 5])
    m = metrics(TABLE8, [[6.0] * 5, [1.0] * 5])
    np.testing.assert_allclose(t.time, 0.7 * 6 * np.array([30.0, 5.0]))
    np.testing.assert_allclose(
        t.jerk, 0.3 * 0.3 * m.jerk_squared_integral.sum(axis=1) / np.array([30.0, 5.0])
    )
    assert t.penalty[0] == 0  # the 30 s timing is within every limit
    excess = (
        np.maximum(m.max_velocity[1] - case.limits.velocity, 0).sum()
        + np.maximum(m.max_acceleration[1] - case.limits.acceleration, 0).sum()
        + np.maximum(m.max_jerk[1] - case.limits.jerk, 0).sum()
    )
    assert t.penalty[1] == pytest.approx(1000 * excess)
    np.testing.assert_allclose(obj([[6.0] * 5, [1.0] * 5]), t.time + t.jerk + t.penalty)


def test_k_t_plus_k_j_must_be_one():
    with pytest.raises(ValueError, match="must equal 1"):
        ObjectiveSettings(k_t=0.7, k_j=0.4)
    assert ObjectiveSettings().with_k_t(0.2).k_j == pytest.approx(0.8)


def test_reference_optimum_matches_paper_notes(reference):
    # the exact constrained optimum: T ~ 19.89 s, intervals ~ 4.63, 4.94, 1.67, 2.62, 6.03, f ~ 97.47
    assert reference.total_time == pytest.approx(19.89, abs=0.01)
    np.testing.assert_allclose(reference.intervals, [4.63, 4.94, 1.67, 2.62, 6.03], atol=0.01)
    assert reference.objective == pytest.approx(97.47, abs=0.01)
    assert reference.feasible


def test_min_time_matches_paper_notes(case):
    mt = min_time(case)
    assert mt.total_time == pytest.approx(13.52, abs=0.01)
    assert mt.feasible
    # Jerk of joints 4 and 6 at their limits at that optimum.
    util = np.array(mt.max_jerk) / case.limits.jerk
    assert util[3] == pytest.approx(1, abs=1e-6) and util[5] == pytest.approx(1, abs=1e-6)


@pytest.mark.parametrize("k_t", [0.7, 0.999])
def test_no_infeasible_candidate_beats_the_constrained_optimum(case, k_t):
    weights = case.objective.with_k_t(k_t)
    obj = TimeJerkObjective(case, weights)
    best = reference_optimum(case, weights).objective
    rng = np.random.default_rng(0)
    X = rng.uniform(obj.lower, obj.upper, (20000, 5))
    # and candidates just outside the feasible set, near the minimum-time timing
    h_mt = np.array(min_time(case).intervals)
    X = np.vstack([X, h_mt * rng.uniform(0.9, 0.9999, (2000, 1)),
                   h_mt * rng.uniform(0.95, 1.0, (2000, 5))])
    ok, _ = feasibility(obj.interpolator.metrics(X), case)
    assert (~ok).sum() > 1000
    assert obj(X[~ok]).min() > best


def test_penalty_weights_matter(case):
    # Near-pure time weighting: without penalty a slightly infeasible timing beats the
    # constrained optimum; with the default penalty it does not.
    weights = case.objective.with_k_t(0.999)
    free = TimeJerkObjective(case, dataclasses.replace(weights, penalty=(0, 0, 0)))
    best = reference_optimum(case, weights).objective
    h = np.array(min_time(case).intervals) * 0.97
    ok, _ = feasibility(free.interpolator.metrics(h[None]), case)
    assert not ok[0]
    assert free(h[None])[0] < best
    assert TimeJerkObjective(case, weights)(h[None])[0] > best


def test_make_feasible_scales_exactly(case):
    h, scale = make_feasible(case, np.full(5, 1.0))
    ok, util = feasibility(case.interpolator().metrics(h), case)
    assert ok and scale > 1
    worst = max(util["velocity"].max(), util["acceleration"].max(), util["jerk"].max())
    assert worst == pytest.approx(1, abs=1e-9)  # stretched just enough
    same, s1 = make_feasible(case, np.full(5, 6.0))
    assert s1 == 1.0 and np.array_equal(same, np.full(5, 6.0))


def test_pareto_front_spans_from_minimum_time_upward():
    from jerklib.baselines.spline_family import pareto_front
    from jerklib.case import parse_case

    slow = parse_case({
        "path": {"via_points": [[0, 0], [170, -120], [-100, 90], [50, 10]]},
        "limits": {"velocity": [20, 20], "acceleration": [10, 10], "jerk": [8, 8]},
        "objective": {"interval_bounds": [0.5, 60]},
    })
    front = pareto_front(slow, points=6)
    T, J = np.array(front.total_time), np.array(front.mean_jerk_squared)
    assert T[0] == pytest.approx(min_time(slow).total_time, rel=1e-6)
    assert T[-1] == pytest.approx(2 * T[0], rel=1e-6)  # the minimum time is above 30 s here
    assert np.all(np.diff(T) > 0) and np.all(np.diff(J) < 0)


# --- hardening (issue 14) ----------------------------------------------------------------------

@pytest.mark.parametrize("bad, match", [
    ([[True] * 5], "intervals must contain only numbers"),
    ([["6"] * 5], "intervals must contain only numbers"),
    ([[1e-80] + [6.0] * 4], r"intervals\[0, 0\] = 1e-80 is outside"),
    (np.empty((0, 5)), "empty batch"),
])
def test_objective_rejects_bad_intervals(case, bad, match):
    from jerklib.errors import InputError

    with pytest.raises(InputError, match=match):
        TimeJerkObjective(case)(bad)


@pytest.mark.parametrize("k_t", [0.0, 0.7, 1.0])
def test_objective_is_finite_at_the_ends_of_the_bounds(case, k_t):
    """Every term finite anywhere inside the widest interval bounds allowed."""
    import warnings

    weights = dataclasses.replace(case.objective, k_t=k_t, k_j=1 - k_t,
                                  interval_bounds=(1e-6, 1e6))
    obj = TimeJerkObjective(case, weights)
    rng = np.random.default_rng(0)
    H = np.vstack([np.full(5, 1e-6), np.full(5, 1e6), [1e-6, 1e6, 1e-6, 1e6, 1e-6],
                   10 ** rng.uniform(-6, 6, (50, 5))])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        t = obj.terms(H)
    for term in (t.time, t.jerk, t.penalty, t.total):
        assert np.all(np.isfinite(term))
