"""TOPP-RA and Ruckig baselines: the paper case's figures, limits, and closed-form 1-joint cases."""

import json

import numpy as np
import pytest

from jerklib.baselines.external import (
    _ExactPath,
    _retime,
    _toppra_path,
    default_grid,
    ruckig_baseline,
    toppra_baseline,
)
from jerklib.case import parse_case
from jerklib.errors import BaselineError, JerklibError
from jerklib.spline import interpolate


@pytest.fixture(scope="module")
def topp(case):
    return toppra_baseline(case)


@pytest.fixture(scope="module")
def ruck(case):
    return ruckig_baseline(case)


def one_joint(h=1.0, distance=10.0):
    """1 joint, 2 via points, 0 -> distance (deg) with v, a, j limits 5, 3, 2."""
    return parse_case({
        "path": {"via_points": [[0.0], [distance]], "reference_intervals": [h]},
        "limits": {"velocity": [5.0], "acceleration": [3.0], "jerk": [2.0]},
    })


# --- TOPP-RA ---------------------------------------------------------------------------------


def test_toppra_duration_on_the_paper_case(topp):
    # about 9.9 s on the 30 s reference spline. By arc length on 2001 points, refined at the end:
    # 9.8637 s; the converged duration is about 9.8565 s (docs/performance.md).
    assert abs(topp.total_time - 9.9) < 0.3
    d = topp.to_dict()
    assert d["spline_duration"] == 30.0 and d["path_parameter"] == "arc_length"
    assert d["grid_size"] > 2001 and d["grid_refinements"] >= 1


def _check_10khz(case, res):
    """Max velocity and acceleration utilization of a TOPP-RA result resampled at 10 kHz."""
    path, grid, refine, _ = _toppra_path(case, res.details["intervals"], "arc_length", None)
    r, _ = _retime(case, path, grid, refine, res.details["tolerance"], res.details["sample_rate"])
    assert r.duration == res.total_time and len(r.grid) == res.details["grid_size"]
    _, dq, ddq, _ = r.at(path, np.linspace(0.0, r.duration, int(r.duration * 10_000) + 1))
    return (np.max(np.abs(dq) / case.limits.velocity),
            np.max(np.abs(ddq) / case.limits.acceleration))


@pytest.fixture(scope="module")
def executed(case):
    from jerklib.planning import plan, settings_with

    h = plan(settings_with(case, algorithm="slsqp")).evaluation.intervals
    return h, toppra_baseline(case, h)


def test_toppra_runs_on_the_executed_path(case, executed):
    h, res = executed
    from scipy.spatial import cKDTree

    def gaps(trajectory):
        dense = trajectory(np.linspace(0, trajectory.duration, 200_001))
        return cKDTree(dense).query(res.motion.q)[0]  # distance to the nearest point, deg

    # every TOPP-RA sample lies on the plan's own geometric path (to the dense sampling's step)
    assert gaps(interpolate(case.via_points, h, **case.boundary)).max() < 1e-2
    # and not on the unoptimized one, which differs by up to about 20 degrees
    other = interpolate(case.via_points, case.reference_intervals, **case.boundary)
    assert gaps(other).max() > 1.0


def test_toppra_executed_path_converged_and_within_limits_at_10khz(case, executed):
    _, res = executed
    fine = toppra_baseline(case, res.details["intervals"], grid_points=8001)
    assert res.total_time == pytest.approx(fine.total_time, rel=1e-3)  # converged to 0.1 %
    assert res.total_time > fine.total_time  # and from above, like 1/G
    v, a = _check_10khz(case, res)
    assert v <= 1 + 1e-3 and a <= 1 + 1e-3
    assert max(v, a) > 0.999  # time-optimal: a limit is reached


def test_toppra_unoptimized_path_within_limits_at_10khz(case, topp):
    v, a = _check_10khz(case, topp)
    assert v <= 1 + 1e-3 and a <= 1 + 1e-3


def test_toppra_by_time_uses_the_end_refined_grid(case):
    res = toppra_baseline(case, parameter="time")
    d = res.to_dict()
    assert d["grid_size"] == 1039 and d["path_parameter"] == "time"
    assert res.total_time == pytest.approx(9.8804, abs=1e-3)


def test_toppra_respects_velocity_and_acceleration(topp, case):
    s = topp.to_dict()
    assert s["velocity_within_limits"] and s["acceleration_within_limits"]
    assert np.all(np.abs(topp.motion.dq) <= case.limits.velocity * (1 + 1e-3))
    assert np.all(np.abs(topp.motion.ddq) <= case.limits.acceleration * (1 + 1e-3))
    # Time-optimal: some acceleration limit is saturated.
    assert s["max_acceleration_utilization"] > 0.999


def test_toppra_jerk_far_above_limits(topp, case):
    s = topp.to_dict()
    assert not s["jerk_within_limits"] and not s["feasible"]
    assert np.all(np.array(s["max_jerk"]) > 100 * case.limits.jerk)
    assert np.all(np.array(s["max_acceleration_jump"]) > 1.0)  # deg/s^2 jumps: unbounded jerk
    assert np.max(np.abs(topp.motion.dddq)) > 100 * case.limits.jerk.max()


def test_toppra_fd_jerk_grows_like_inverse_step(case):
    coarse = toppra_baseline(case, rate=100, jerk_step=1e-2).to_dict()
    fine = toppra_baseline(case, rate=100, jerk_step=1e-3).to_dict()
    ratio = np.array(fine["max_jerk"]) / np.array(coarse["max_jerk"])
    assert np.all(ratio > 3)  # a jump contributes jump / step
    assert fine["mean_jerk_squared"] > 3 * coarse["mean_jerk_squared"]


def test_toppra_stays_on_the_geometric_path(topp, case):
    q0, qT = topp.motion.q[0], topp.motion.q[-1]
    np.testing.assert_allclose(q0, case.via_points[0], atol=1e-9)
    np.testing.assert_allclose(qT, case.via_points[-1], atol=1e-9)
    np.testing.assert_allclose(topp.motion.dq[[0, -1]], 0, atol=1e-6)
    for p in case.via_points[1:-1]:  # passes each via point, to within one 1 ms sample
        assert np.min(np.max(np.abs(topp.motion.q - p), axis=1)) < 0.15


def test_toppra_samples_agree_with_toppra_output(case):
    import toppra.algorithm
    import toppra.constraint

    tr = interpolate(case.via_points, case.reference_intervals)
    path = _ExactPath(tr)
    algo = toppra.algorithm.TOPPRA(
        [
            toppra.constraint.JointVelocityConstraint(case.limits.velocity),
            toppra.constraint.JointAccelerationConstraint(case.limits.acceleration),
        ],
        path,
        gridpoints=default_grid(tr.duration),
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    out = algo.compute_trajectory(0, 0)
    res = toppra_baseline(case, rate=50, parameter="time")
    assert res.total_time == pytest.approx(out.duration, rel=1e-12)
    for k, ours in enumerate((res.motion.q, res.motion.dq, res.motion.ddq)):
        np.testing.assert_allclose(out(res.motion.t, k), ours, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("h", [0.5, 5.0])
def test_toppra_one_joint_is_the_trapezoid(h):
    # A monotone 1-joint path retimed under v, a limits is the trapezoidal profile:
    # T = d / v + v / a = 10 / 5 + 5 / 3 = 3.667 s, whatever the spline timing h.
    res = toppra_baseline(one_joint(h))
    assert res.total_time == pytest.approx(10 / 5 + 5 / 3, rel=3e-3)
    assert res.to_dict()["max_velocity_utilization"] == pytest.approx(1.0, abs=1e-3)
    assert res.to_dict()["acceleration_within_limits"]
    assert not res.to_dict()["feasible"]  # jerk 2 deg/s^3 is far exceeded


def test_toppra_failure_is_explicit(case, monkeypatch):
    import toppra.algorithm

    monkeypatch.setattr(toppra.algorithm.TOPPRA, "compute_trajectory", lambda self, a, b: None)
    with pytest.raises(BaselineError, match="toppra could not parametrize"):
        toppra_baseline(case)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"grid_points": 1},
        {"grid_points": 100.5},
        {"grid_points": [0.0, 10.0, 30.0]},  # path positions are not an option
        {"intervals": [6, 6]},
        {"rate": 0.0},
        {"jerk_step": -1.0},
        {"rate": float("nan")},
        {"jerk_step": True},
    ],
)
def test_toppra_rejects_bad_input(case, kwargs):
    with pytest.raises(JerklibError):
        toppra_baseline(case, **kwargs)


def test_summaries_are_json_ready(topp, ruck):
    for summary in (topp, ruck):  # plain JSON types only: a round trip gives them back equal
        d = summary.to_dict()
        assert json.loads(json.dumps(d, allow_nan=False)) == d


# --- Ruckig ----------------------------------------------------------------------------------


def test_ruckig_total_on_the_paper_case(ruck):
    # a full stop at every via point: 15.84 s in total (measured 15.836 s).
    assert ruck.total_time == pytest.approx(15.84, abs=0.05)
    assert sum(ruck.to_dict()["segment_durations"]) == pytest.approx(ruck.total_time, rel=1e-12)
    assert len(ruck.to_dict()["segment_durations"]) == 5


def test_ruckig_respects_all_limits(ruck, case):
    s = ruck.to_dict()
    assert s["feasible"]
    tol = 1 + 1e-9
    assert np.all(np.abs(ruck.motion.dq) <= case.limits.velocity * tol)
    assert np.all(np.abs(ruck.motion.ddq) <= case.limits.acceleration * tol)
    assert np.all(np.abs(ruck.motion.dddq) <= case.limits.jerk * tol)
    assert np.all(np.array(s["max_jerk"]) <= case.limits.jerk * tol)
    sampled_v = np.max(np.abs(ruck.motion.dq), axis=0)  # exact maxima bound the 1 ms sample
    assert np.all(np.array(s["max_velocity"]) >= sampled_v - 1e-9)
    np.testing.assert_allclose(s["max_velocity"], sampled_v, rtol=1e-4)
    # Time-optimal under jerk limits: the limiting joints use their full jerk.
    assert np.any(np.isclose(s["max_jerk"], case.limits.jerk))


def test_ruckig_stops_at_every_via_point(ruck, case):
    starts = np.array(ruck.to_dict()["segment_starts"])
    idx = np.searchsorted(ruck.motion.t, starts)
    np.testing.assert_allclose(ruck.motion.t[idx], starts, atol=1e-12)
    np.testing.assert_allclose(ruck.motion.q[idx], case.via_points, atol=1e-8)
    np.testing.assert_allclose(ruck.motion.dq[idx], 0, atol=1e-8)
    np.testing.assert_allclose(ruck.motion.ddq[idx], 0, atol=1e-8)


def test_ruckig_samples_agree_with_at_time_and_differences(ruck, case):
    import ruckig

    N = case.n_joints
    inp = ruckig.InputParameter(N)
    inp.current_position = case.via_points[0].tolist()
    inp.target_position = case.via_points[1].tolist()
    inp.max_velocity = case.limits.velocity.tolist()
    inp.max_acceleration = case.limits.acceleration.tolist()
    inp.max_jerk = case.limits.jerk.tolist()
    traj = ruckig.Trajectory(N)
    ruckig.Ruckig(N).calculate(inp, traj)
    rows = np.flatnonzero(ruck.motion.t < ruck.to_dict()["segment_durations"][0])[::97]
    for k in rows:
        p, v, a = traj.at_time(ruck.motion.t[k])
        np.testing.assert_allclose(ruck.motion.q[k], p, atol=1e-9)
        np.testing.assert_allclose(ruck.motion.dq[k], v, atol=1e-9)
        np.testing.assert_allclose(ruck.motion.ddq[k], a, atol=1e-9)
    # Exact jerk integral vs the sampled piecewise-constant jerk (1 ms rectangles).
    sampled = np.sum(ruck.motion.dddq[:-1] ** 2 * np.diff(ruck.motion.t)[:, None]) / ruck.total_time
    assert sampled == pytest.approx(ruck.to_dict()["mean_jerk_squared"], rel=1e-2)
    fd = np.diff(ruck.motion.ddq, axis=0) / np.diff(ruck.motion.t)[:, None]
    assert np.max(np.abs(fd)) <= case.limits.jerk.max() * (1 + 1e-6)


def test_ruckig_one_joint_closed_form():
    # Rest to rest over d = 10 with j = 2 and neither a = 3 nor v = 5 reached: four jerk phases
    # of t_j = (d / (2 j))**(1/3), T = 4 t_j; integral of jerk^2 = j^2 T.
    res = ruckig_baseline(one_joint())
    tj = (10 / (2 * 2)) ** (1 / 3)
    assert res.total_time == pytest.approx(4 * tj, rel=1e-9)
    assert res.to_dict()["max_velocity"][0] == pytest.approx(2 * tj**2, rel=1e-6)
    assert res.to_dict()["max_acceleration"][0] == pytest.approx(2 * tj, rel=1e-6)
    assert res.to_dict()["mean_jerk_squared"] == pytest.approx(4.0, rel=1e-9)
    assert res.to_dict()["feasible"]
    np.testing.assert_allclose(res.motion.q[[0, -1], 0], [0, 10], atol=1e-9)


def test_ruckig_is_slower_than_toppra_but_jerk_feasible(topp, ruck):
    assert topp.total_time < ruck.total_time < 30.0
    assert ruck.to_dict()["feasible"] and not topp.to_dict()["feasible"]


def test_toppra_path_that_stops_inside_is_parametrized_by_time(recwarn):
    # one joint out and back: its velocity vanishes at the turn, where arc length flips
    case = parse_case({
        "path": {"via_points": [[0.0], [10.0], [0.0]], "reference_intervals": [2.0, 2.0]},
        "limits": {"velocity": [5.0], "acceleration": [3.0], "jerk": [2.0]},
    })
    res = toppra_baseline(case)
    d = res.to_dict()
    assert d["path_parameter"] == "time" and "path_parameter_note" in d
    assert d["velocity_within_limits"] and d["acceleration_within_limits"]
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_method_labels_carry_the_installed_versions(topp, ruck):
    from importlib.metadata import version

    assert f"toppra {version('toppra')}," in topp.method
    assert ruck.method.startswith(f"Ruckig {version('ruckig')} community")
