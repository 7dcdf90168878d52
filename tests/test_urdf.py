"""URDF robots through pinocchio (issue 12 item 1): FK against pinocchio's own and against DH."""

import pickle
import sys

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from urdf_models import dh_urdf, write  # noqa: E402

from jerklib.case import load_case, parse_case  # noqa: E402
from jerklib.errors import CaseError, InputError  # noqa: E402
from jerklib.kinematics import (  # noqa: E402
    PAPER_ROBOT,
    Robot,
    joint_positions,
    tool_pose,
)
from jerklib.urdf import UrdfRobot, example_robots_dir  # noqa: E402

RNG = np.random.default_rng(12)
# UR5's published DH parameters (Universal Robots), mm and deg
UR5_DH = Robot(a=(0, -425, -392.25, 0, 0, 0), alpha=(90, 0, 0, 90, -90, 0),
               d=(89.159, 0, 0, 109.15, 94.65, 82.3))


@pytest.fixture(scope="module")
def ur5():
    return UrdfRobot.example("ur5")


@pytest.fixture(scope="module")
def paper_urdf(tmp_path_factory):
    return write(tmp_path_factory.mktemp("urdf"), "paper.urdf", dh_urdf(PAPER_ROBOT))


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_fk_agrees_with_pinocchio_forward_kinematics(name):
    robot = UrdfRobot.example(name)
    full = pin.buildModelFromUrdf(robot.urdf)  # the whole model, nothing locked
    data = full.createData()
    q = RNG.uniform(-170, 170, (20, robot.n_joints))
    frames = robot.fk(q)
    assert frames.shape == (20, robot.n_joints + 2, 4, 4)
    tip = full.getFrameId(robot.tip)
    for k in range(len(q)):
        qf = pin.neutral(full)
        for j, joint in enumerate(robot.joint_names):
            qf[full.joints[full.getJointId(joint)].idx_q] = np.radians(q[k, j])
        pin.forwardKinematics(full, data, qf)
        pin.updateFramePlacements(full, data)
        T = data.oMf[tip].homogeneous.copy()
        T[:3, 3] *= 1000
        np.testing.assert_allclose(frames[k, -1], T, rtol=0, atol=1e-9)
        for j, joint in enumerate(robot.joint_names):
            Tj = data.oMi[full.getJointId(joint)].homogeneous.copy()
            Tj[:3, 3] *= 1000
            np.testing.assert_allclose(frames[k, j + 1], Tj, rtol=0, atol=1e-9)


def test_panda_uses_the_seven_arm_joints():
    robot = UrdfRobot.example("panda")
    assert robot.joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert robot.position_limits.shape == (7, 2)
    np.testing.assert_allclose(robot.effort_limits, [87] * 4 + [12] * 3)


def test_a_dh_robot_written_as_urdf_agrees_with_dh_fk(paper_urdf):
    robot = UrdfRobot(str(paper_urdf), tip="tool")
    q = RNG.uniform(-180, 180, (200, 6))
    np.testing.assert_allclose(tool_pose(robot, q), tool_pose(PAPER_ROBOT, q), rtol=0,
                               atol=1e-9)
    # the joint origins are the DH origins of frames 0..N-1 (joint i's axis is z of frame i-1)
    np.testing.assert_allclose(joint_positions(robot, q)[:, 1:-1],
                               joint_positions(PAPER_ROBOT, q)[:, :-1], rtol=0, atol=1e-9)


def test_ur5_urdf_agrees_with_its_published_dh_parameters():
    # with base = "base" (the URDF's frame of the controller, 180 deg about z from base_link);
    # the URDF writes pi/2 with 11 digits, hence 1e-7 mm rather than 1e-9
    robot = UrdfRobot.example("ur5", base="base")
    q = RNG.uniform(-180, 180, (200, 6))
    np.testing.assert_allclose(tool_pose(robot, q), tool_pose(UR5_DH, q), rtol=0, atol=1e-7)


def test_continuous_joints(tmp_path):
    path = write(tmp_path, "c.urdf", dh_urdf(PAPER_ROBOT, continuous=(0, 5)))
    robot = UrdfRobot(str(path), tip="tool")
    assert robot.position_limits is None  # a continuous joint has none
    q = RNG.uniform(-180, 180, (50, 6))
    np.testing.assert_allclose(tool_pose(robot, q), tool_pose(PAPER_ROBOT, q), atol=1e-9)


def test_jacobian_matches_finite_differences_and_dh(ur5, paper_urdf):
    q = RNG.uniform(-150, 150, (5, 6))
    J = ur5.jacobian(q)
    eps = 1e-6  # deg
    for k in range(len(q)):
        for j in range(6):
            dq = np.zeros(6)
            dq[j] = eps
            dp = (tool_pose(ur5, q[k] + dq)[:3, 3] - tool_pose(ur5, q[k] - dq)[:3, 3]) / (
                2 * np.radians(eps))
            np.testing.assert_allclose(J[k, :3, j], dp, atol=1e-4)
    robot = UrdfRobot(str(paper_urdf), tip="tool")
    np.testing.assert_allclose(robot.jacobian(q), PAPER_ROBOT.jacobian(q), atol=1e-9)
    assert robot.jacobian(q[0]).shape == (6, 6)


def test_both_robots_offer_one_interface(ur5, paper_urdf):
    """The DH and the URDF robot answer the same calls; only the URDF one has dynamics."""
    q = np.array([10.0, -60.0, 70.0, -90.0, -80.0, 20.0])
    for robot in (PAPER_ROBOT, ur5):
        assert len(robot.joint_names) == robot.n_joints == 6 and robot.reach > 0
        pose = robot.tool_pose(q)
        np.testing.assert_array_equal(pose, tool_pose(robot, q))
        np.testing.assert_array_equal(robot.joint_positions(q), joint_positions(robot, q))
        np.testing.assert_allclose(robot.ik(pose, q + 3.0), q, atol=1e-6)
        np.testing.assert_allclose(robot.ik_path(pose[None], q + 3.0), q[None], atol=1e-6)
        assert robot.jacobian(q).shape == (6, 6)
    assert PAPER_ROBOT.joint_names == tuple(f"joint{j}" for j in range(1, 7))
    assert PAPER_ROBOT.urdf is None and PAPER_ROBOT.position_limits is None
    assert ur5.urdf.endswith(".urdf") and ur5.position_limits.shape == (6, 2)
    assert ur5.has_dynamics and not PAPER_ROBOT.has_dynamics
    with pytest.raises(InputError, match="torques need a robot with dynamics"):
        PAPER_ROBOT.inverse_dynamics(np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 6)))
    np.testing.assert_allclose(UrdfRobot(str(paper_urdf), tip="tool").root_in_base, np.eye(4))


def test_ik_round_trip(ur5):
    q = np.array([20.0, -70.0, 80.0, -100.0, -80.0, 30.0])
    res = ur5.ik_solve(tool_pose(ur5, q), q + 4.0)
    np.testing.assert_allclose(res.q, q, atol=1e-6)
    assert res.position_error < 1e-6


def test_pickle_rebuilds_the_model(ur5):
    copy = pickle.loads(pickle.dumps(ur5))
    q = RNG.uniform(-90, 90, (3, 6))
    np.testing.assert_array_equal(copy.fk(q), ur5.fk(q))


def test_example_folder_is_the_package_share():
    folder = example_robots_dir()
    assert (folder / "ur_description" / "urdf" / "ur5_robot.urdf").is_file()


UR5_CASE = """
[robot]
example = "ur5"
[path]
via_points = [[0, -90, 90, -90, -90, 0], [40, -60, 60, -100, -90, 30]]
[limits]
acceleration = [300, 300, 300, 400, 400, 400]
jerk = [1500, 1500, 1500, 2000, 2000, 2000]
"""


def _case(text: str, tmp_path, name="case.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_case(path)


def test_urdf_limits_are_the_case_defaults(tmp_path, ur5):
    case = _case(UR5_CASE, tmp_path)
    np.testing.assert_allclose(case.limits.velocity, np.degrees([3.15] * 3 + [3.2] * 3))
    np.testing.assert_allclose(case.limits.torque, [150, 150, 150, 28, 28, 28])
    np.testing.assert_allclose(case.limits.position[2], [-180, 180])
    over = _case(UR5_CASE + 'velocity = [10, 10, 10, 10, 10, 10]\ntorque = "none"\n'
                 'position = [[-200, 200]] * 6\n'.replace("[[-200, 200]] * 6",
                                                       "[" + "[-200, 200], " * 6 + "]"),
                 tmp_path)
    np.testing.assert_allclose(over.limits.velocity, 10)
    assert over.limits.torque is None
    np.testing.assert_allclose(over.limits.position, [[-200, 200]] * 6)


def test_relative_urdf_path_and_tip(tmp_path):
    write(tmp_path, "paper.urdf", dh_urdf(PAPER_ROBOT))
    text = UR5_CASE.replace('example = "ur5"', 'urdf = "paper.urdf"\ntip = "tool"')
    case = _case(text, tmp_path)
    assert isinstance(case.robot, UrdfRobot) and case.robot.joint_names[0] == "j1"
    np.testing.assert_allclose(case.limits.torque, [50, 51, 52, 53, 54, 55])


def test_tool_poses_by_ik_with_a_urdf_robot(tmp_path, ur5):
    q = np.array([[0.0, -90, 90, -90, -90, 0], [30.0, -70, 80, -100, -80, 20]])
    from scipy.spatial.transform import Rotation

    T = tool_pose(ur5, q)
    rows = np.hstack([T[:, :3, 3], Rotation.from_matrix(T[:, :3, :3]).as_euler("xyz",
                                                                              degrees=True)])
    text = UR5_CASE.replace("via_points = [[0, -90, 90, -90, -90, 0], [40, -60, 60, -100, -90, "
                            "30]]", f"tool_poses = {rows.tolist()}\nik_seed = "
                                    f"{(q[0] + 3).tolist()}")
    case = _case(text, tmp_path)
    np.testing.assert_allclose(case.via_points, q, atol=1e-6)


def test_acceleration_and_jerk_must_be_given(tmp_path):
    with pytest.raises(CaseError, match="a URDF has no acceleration or jerk limits"):
        _case(UR5_CASE.replace("acceleration = [300, 300, 300, 400, 400, 400]\n", ""), tmp_path)


def test_missing_pinocchio_names_the_extra(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "pinocchio", None)  # import pinocchio -> ImportError
    with pytest.raises(CaseError, match=r"needs the robots extra: pip install -e '\.\[robots\]'"):
        _case(UR5_CASE, tmp_path)


def test_dh_case_unchanged_without_pinocchio(monkeypatch, case):
    monkeypatch.setitem(sys.modules, "pinocchio", None)
    from jerklib.evaluation import evaluate

    assert evaluate(case, [6.0] * 5).feasible


def test_parse_errors_name_the_key():
    base = {"path": {"via_points": [[0.0] * 6] * 2},
            "limits": {"acceleration": [1.0] * 6, "jerk": [1.0] * 6}}
    with pytest.raises(CaseError, match="give a DH table"):
        parse_case({**base, "robot": {"example": "ur5", "a": [0.0] * 6}})
    with pytest.raises(CaseError, match="needs a URDF robot"):
        parse_case({"path": base["path"], "limits": {**base["limits"], "velocity": [1.0] * 6},
                    "robot": {"a": [0.0] * 6, "alpha": [0.0] * 6, "d": [0.0] * 6,
                              "payload_mass": 1.0}})
    with pytest.raises(InputError, match="torque needs a \\[robot\\] with dynamics"):
        parse_case({"path": base["path"], "limits": {**base["limits"], "velocity": [1.0] * 6,
                                                     "torque": [1.0] * 6}})
