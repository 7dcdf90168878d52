"""Tests of jerklib.kinematics: the paper's Eq. (22), an independent FK, IK round trips, edges.

Eq. (22) of the paper is the tool pose at P5 of Table 8, printed in metres. Two discrepancies are
asserted explicitly rather than hidden:

- entry (2, 2) is printed 0.2306; FK gives 0.2360 (a transposed-digit typo: with 0.2360 the
  rotation matrix is orthonormal, with 0.2306 it is not);
- z: FK gives about 210.9 mm where Eq. (22) prints 0.0139 m = 13.9 mm, a difference of about
  197 mm that the paper does not explain (x and y agree to 0.1 mm).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jerklib.errors import InputError, JerklibError
from jerklib.kinematics import (
    PAPER_ROBOT,
    Robot,
    UnreachablePoseError,
    joint_positions,
    tool_pose,
)
from jerklib.paper.printed import EQ22_PRINTED, TABLE8

P5 = TABLE8[5]  # the last via point (P0..P5), degrees
EQ22_ROT = EQ22_PRINTED[:3, :3].copy()
EQ22_ROT[1, 1] = 0.2360  # typo fix: printed 0.2306


# ---------------------------------------------------------------- the paper's Eq. (22)


def test_paper_robot_is_table7():
    assert PAPER_ROBOT.a == (40.0, 280.0, 70.0, 0.0, 0.0, 0.0)
    assert PAPER_ROBOT.alpha == (90.0, 0.0, 90.0, -90.0, 90.0, 0.0)
    assert PAPER_ROBOT.d == (335.0, 0.0, 0.0, 313.0, 0.0, 0.0)
    assert PAPER_ROBOT.offset == (0.0,) * 6


def test_fk_p5_rotation_matches_eq22_corrected():
    pose = tool_pose(PAPER_ROBOT, P5)
    np.testing.assert_allclose(pose[:3, :3], EQ22_ROT, atol=5e-3, rtol=0)


def test_eq22_entry_22_is_a_typo():
    pose = tool_pose(PAPER_ROBOT, P5)
    # FK matches the corrected digit tightly and misses the printed one.
    assert abs(pose[1, 1] - 0.2360) < 5e-4
    assert abs(pose[1, 1] - 0.2306) > 5e-3
    # The corrected matrix is a rotation (to print precision); the printed one is not.
    dev = lambda r: np.max(np.abs(r.T @ r - np.eye(3)))  # noqa: E731
    assert dev(EQ22_ROT) < 1e-3
    assert dev(EQ22_PRINTED[:3, :3]) > 1e-3


def test_fk_p5_xy_match_eq22():
    pose = tool_pose(PAPER_ROBOT, P5)
    np.testing.assert_allclose(pose[:2, 3], 1000.0 * EQ22_PRINTED[:2, 3], atol=0.1, rtol=0)


def test_fk_p5_z_has_unexplained_197mm_offset():
    # Unexplained in the paper: FK z = 210.9 mm, Eq. (22) z = 13.9 mm.
    z = tool_pose(PAPER_ROBOT, P5)[2, 3]
    assert z == pytest.approx(210.9, abs=0.1)
    assert z - 1000.0 * EQ22_PRINTED[2, 3] == pytest.approx(197.0, abs=0.5)


# ---------------------------------------------------------------- independent FK


def _dh(theta_deg, d, a, alpha_deg):
    """One standard DH link as a product of elementary 4x4 transforms (built independently)."""
    t, al = np.radians(theta_deg), np.radians(alpha_deg)
    rz = np.array(
        [[np.cos(t), -np.sin(t), 0, 0], [np.sin(t), np.cos(t), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    )
    tz = np.eye(4)
    tz[2, 3] = d
    tx = np.eye(4)
    tx[0, 3] = a
    c, s = np.cos(al), np.sin(al)
    rx = np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])
    return rz @ tz @ tx @ rx


def _fk_loop(robot, q):
    frames = [np.eye(4)]
    for i in range(robot.n_joints):
        link = _dh(q[i] + robot.offset[i], robot.d[i], robot.a[i], robot.alpha[i])
        frames.append(frames[-1] @ link)
    return np.array(frames)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fk_matches_plain_loop_random_robot(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    robot = Robot(
        a=rng.uniform(-300, 300, n),
        alpha=rng.uniform(-180, 180, n),
        d=rng.uniform(-300, 300, n),
        offset=rng.uniform(-90, 90, n),
    )
    q = rng.uniform(-180, 180, (20, n))
    frames = robot.fk(q)
    for k in range(q.shape[0]):
        np.testing.assert_allclose(frames[k], _fk_loop(robot, q[k]), atol=1e-9, rtol=0)


def test_fk_matches_plain_loop_paper_robot():
    q = np.random.default_rng(3).uniform(-180, 180, (10, 6))
    frames = PAPER_ROBOT.fk(q)
    for k in range(10):
        np.testing.assert_allclose(frames[k], _fk_loop(PAPER_ROBOT, q[k]), atol=1e-9, rtol=0)


def test_fk_zero_configuration_by_hand():
    # q = 0: frame 1 at (40, 0, 335) with z1 = -Y; a2, a3 along X reach (390, 0, 335); alpha2 = 0
    # and alpha3 = 90 deg turn z3 to -Z, so d4 = 313 goes down to z = 22; the wrist adds nothing.
    p = joint_positions(PAPER_ROBOT, np.zeros(6))
    expected = [[0, 0, 0], [40, 0, 335], [320, 0, 335], [390, 0, 335]] + [[390, 0, 22]] * 3
    np.testing.assert_allclose(p, expected, atol=1e-9)


# ---------------------------------------------------------------- shapes and edge cases


def test_shapes_batch_and_single():
    q = np.random.default_rng(4).uniform(-90, 90, (7, 6))
    assert PAPER_ROBOT.fk(q).shape == (7, 7, 4, 4)
    assert tool_pose(PAPER_ROBOT, q).shape == (7, 4, 4)
    assert joint_positions(PAPER_ROBOT, q).shape == (7, 7, 3)
    assert PAPER_ROBOT.fk(q[0]).shape == (7, 4, 4)
    assert tool_pose(PAPER_ROBOT, q[0]).shape == (4, 4)
    assert joint_positions(PAPER_ROBOT, q[0]).shape == (7, 3)
    np.testing.assert_array_equal(PAPER_ROBOT.fk(q[0]), PAPER_ROBOT.fk(q[:1])[0])
    np.testing.assert_array_equal(PAPER_ROBOT.fk(q)[:, 0], np.broadcast_to(np.eye(4), (7, 4, 4)))
    assert PAPER_ROBOT.fk(np.zeros((0, 6))).shape == (0, 7, 4, 4)


def test_one_joint_robot():
    robot = Robot(a=[100.0], alpha=[0.0], d=[50.0])
    p = joint_positions(robot, [[0.0], [90.0], [180.0]])
    assert p.shape == (3, 2, 3)
    np.testing.assert_allclose(p[:, 1], [[100, 0, 50], [0, 100, 50], [-100, 0, 50]], atol=1e-12)
    q = robot.ik(tool_pose(robot, [30.0]), [20.0])
    np.testing.assert_allclose(q, [30.0], atol=1e-9)


def test_offset_shifts_joint_angle():
    robot = Robot(a=[100.0], alpha=[0.0], d=[0.0], offset=[90.0])
    np.testing.assert_allclose(joint_positions(robot, [0.0])[1], [0, 100, 0], atol=1e-12)


def test_integer_input_equals_float():
    qi = np.array([[30, -45, 10, 0, 90, -120]])
    np.testing.assert_array_equal(PAPER_ROBOT.fk(qi), PAPER_ROBOT.fk(qi.astype(float)))
    as_list = PAPER_ROBOT.fk([30, -45, 10, 0, 90, -120])
    np.testing.assert_array_equal(as_list, PAPER_ROBOT.fk(qi)[0])


@pytest.mark.parametrize(
    "q, match",
    [
        (np.zeros(5), "5 joint values per configuration but the robot has 6 joints"),
        (np.zeros((2, 7)), "7 joint values"),
        (np.zeros((2, 3, 6)), r"shape \(M, 6\) or \(6,\)"),
        (np.float64(1.0), r"shape \(M, 6\) or \(6,\)"),
        ([[0, 0, np.nan, 0, 0, 0]], r"q\[0, 2\] is not finite"),
        ([0, 0, 0, np.inf, 0, 0], r"q\[3\] is not finite"),
        (["a"] * 6, "q must contain only numbers"),
    ],
)
def test_bad_q_raises_clear_value_error(q, match):
    with pytest.raises(JerklibError, match=match):
        PAPER_ROBOT.fk(q)
    assert issubclass(InputError, ValueError) and issubclass(InputError, JerklibError)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(a=[0] * 6, alpha=[0] * 5, d=[0] * 6), "robot.alpha has 5 entries but robot.a has 6"),
        (dict(a=[0] * 6, alpha=[0] * 6, d=[0] * 7), "robot.d has 7 entries but robot.a has 6"),
        (dict(a=[0] * 2, alpha=[0] * 2, d=[0] * 2, offset=[0]), "robot.offset has 1 entries"),
        (dict(a=[], alpha=[], d=[]), "at least 1 joint"),
        (dict(a=[0, np.nan], alpha=[0, 0], d=[0, 0]), r"robot.a\[1\] is not finite"),
        (dict(a=[0, 0], alpha=[0, np.inf], d=[0, 0]), r"robot.alpha\[1\] is not finite"),
        (dict(a=[[0, 0]], alpha=[0, 0], d=[0, 0]), "robot.a must be 1-D"),
        (dict(a=["x"], alpha=[0], d=[0]), "robot.a must contain only numbers"),
    ],
)
def test_bad_robot_raises(kwargs, match):
    with pytest.raises(JerklibError, match=match):
        Robot(**kwargs)


def test_robot_is_immutable_data():
    r = Robot(a=np.array([1.0, 2.0]), alpha=[0, 90], d=(3, 4), name="x")
    assert r.a == (1.0, 2.0) and r.alpha == (0.0, 90.0) and r.d == (3.0, 4.0)
    assert r == Robot(a=[1, 2], alpha=[0, 90], d=[3, 4], name="x")
    hash(r)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.a = (0.0, 0.0)


# ---------------------------------------------------------------- inverse kinematics


def _rot_angle(r1, r2):
    c = (np.trace(r1.T @ r2) - 1.0) / 2.0
    # arccos is ill-conditioned near 1; use the skew part for small angles.
    s = np.linalg.norm(r1.T @ r2 - r2.T @ r1) / (2 * np.sqrt(2))
    return float(np.arctan2(s, c))


def test_ik_round_trip_random():
    rng = np.random.default_rng(5)
    q = rng.uniform(-150, 150, (25, 6))
    for qk in q:
        target = tool_pose(PAPER_ROBOT, qk)
        seed = qk + rng.normal(0.0, 8.0, 6)
        res = PAPER_ROBOT.ik_solve(target, seed)
        got = tool_pose(PAPER_ROBOT, res.q)
        assert np.linalg.norm(got[:3, 3] - target[:3, 3]) < 1e-6
        assert _rot_angle(got[:3, :3], target[:3, :3]) < 1e-9
        assert res.position_error < 1e-6 and res.orientation_error < 1e-9
        assert np.all(np.abs(res.q - seed) <= 180.0)
        assert res.nfev < 100


def test_ik_recovers_p5_from_nearby_seed():
    q = PAPER_ROBOT.ik(tool_pose(PAPER_ROBOT, P5), P5 + 5.0)
    np.testing.assert_allclose(q, P5, atol=1e-7)


def test_ik_unreachable_raises_with_residual():
    pose = np.eye(4)
    pose[:3, 3] = [5000.0, 0.0, 0.0]  # reach is < 1100 mm
    with pytest.raises(UnreachablePoseError, match="position error") as info:
        PAPER_ROBOT.ik(pose, np.zeros(6))
    err = info.value
    assert isinstance(err, JerklibError) and isinstance(err, ValueError)
    assert err.position_error > 3000.0
    assert err.q.shape == (6,)


@pytest.mark.parametrize(
    "pose, match",
    [
        (np.eye(3), r"shape \(4, 4\)"),
        (np.full((4, 4), np.nan), r"pose\[0, 0\] is not finite"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "not a proper rotation"),
        (2 * np.eye(4), "last row"),
    ],
)
def test_ik_bad_pose(pose, match):
    with pytest.raises(JerklibError, match=match):
        PAPER_ROBOT.ik(pose, np.zeros(6))


def test_ik_bad_seed():
    with pytest.raises(JerklibError, match="seed must have shape"):
        PAPER_ROBOT.ik(np.eye(4), np.zeros((2, 6)))
    with pytest.raises(JerklibError, match="5 joint values"):
        PAPER_ROBOT.ik(np.eye(4), np.zeros(5))


def test_ik_path_chains_seeds():
    s = np.linspace(0.0, 1.0, 30)[:, None]
    q_path = (1 - s) * P5 + s * (P5 + [20, -15, 10, 30, 20, -25])
    poses = tool_pose(PAPER_ROBOT, q_path)
    q = PAPER_ROBOT.ik_path(poses, q_path[0] + 3.0)
    assert q.shape == (30, 6)
    np.testing.assert_allclose(q, q_path, atol=1e-6)


def test_ik_path_names_failing_index():
    poses = tool_pose(PAPER_ROBOT, np.tile(P5, (3, 1)))
    poses[2, :3, 3] = [0.0, 0.0, 5000.0]
    with pytest.raises(UnreachablePoseError, match=r"poses\[2\]"):
        PAPER_ROBOT.ik_path(poses, P5)
    with pytest.raises(JerklibError, match=r"shape \(M, 4, 4\)"):
        PAPER_ROBOT.ik_path(np.eye(4), P5)
