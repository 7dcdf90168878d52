"""Serial-manipulator kinematics: a DH robot as immutable data, batched FK, numerical IK.

Conventions
-----------
Standard (distal) Denavit-Hartenberg parameters, one row per joint, all joints revolute::

    T_i = Rz(theta_i + offset_i) @ Tz(d_i) @ Tx(a_i) @ Rx(alpha_i)

Lengths are in millimetres and angles in degrees at the interface (radians only inside).
A ``Robot`` holds no joint state: every function takes the configuration ``q`` explicitly
(robotics-toolbox's DH tables, without its stored ``robot.q``).

The paper's robot
-----------------
``PAPER_ROBOT`` is Table 7 of the paper (a = 40, 280, 70, 0, 0, 0 mm; alpha = 90, 0, 90, -90,
90, 0 deg; d = 335, 0, 0, 313, 0, 0 mm; offsets 0). It is here for tests and examples; the
canonical source for a run is the case file.

Checked against Eq. (22) (the tool pose at P5 of Table 8, printed in metres):

- the rotation agrees to 5e-3, once the printed entry (2, 2) ``0.2306`` is read as ``0.2360``
  (a transposition typo: FK gives 0.2360 and the matrix is then orthonormal);
- x, y agree to 0.1 mm (327.5, 182.5 mm);
- z does not: FK gives about 210.9 mm where Eq. (22) prints 0.0139 m = 13.9 mm. The difference,
  about 197 mm, is an offset the paper does not explain (no base or tool transform is given).
  jerklib does not invent one; ``tests/test_kinematics.py`` asserts the difference explicitly.

Inverse kinematics
------------------
``ik`` is numerical: Levenberg-Marquardt (``scipy.optimize.least_squares(method="lm")``) with the
analytic geometric Jacobian, on the residual ``[p(q) - p*, L * rotvec(R(q) R*^T)]`` (position in
mm, orientation in rad scaled by the length ``L`` = the robot's reach, so both are comparable).
It returns the solution closest to the seed (each angle wrapped to within 180 deg of the seed) or
raises ``UnreachablePoseError`` with the residual when it does not reach the tolerances.

URDF robots
-----------
Every function here also takes a ``jerklib.urdf.UrdfRobot``: FK from pinocchio (``fk`` then
gives N + 2 frames: base, each joint's frame, tip), IK by the same Levenberg-Marquardt (a
damped least-squares method) on pinocchio's frame Jacobian.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from jerklib.errors import InputError
from jerklib.urdf import UrdfRobot

__all__ = [
    "PAPER_ROBOT",
    "IKResult",
    "Robot",
    "UnreachablePoseError",
    "check_joint_angles",
    "fk",
    "ik",
    "ik_path",
    "ik_solve",
    "joint_positions",
    "tool_pose",
]


class UnreachablePoseError(InputError):
    """IK did not reach the pose within tolerance (outside the workspace, or not from this seed).

    Attributes
    ----------
    position_error : float
        Remaining position error, mm.
    orientation_error : float
        Remaining orientation error (rotation angle), rad.
    q : ndarray, shape (N,)
        The best configuration found, degrees.
    """

    def __init__(self, message: str, position_error: float, orientation_error: float, q):
        super().__init__(message)
        self.position_error = float(position_error)
        self.orientation_error = float(orientation_error)
        self.q = np.asarray(q, dtype=float)


def _as_param_tuple(name: str, value) -> tuple[float, ...]:
    """Validate one DH column and return it as a tuple of floats."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"robot.{name} must be a sequence of numbers ({exc})") from None
    if arr.ndim != 1:
        raise InputError(f"robot.{name} must be 1-D (one entry per joint), got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise InputError(f"robot.{name}[{i}] is not finite ({arr[i]})")
    return tuple(float(x) for x in arr)


@dataclass(frozen=True)
class Robot:
    """A serial manipulator with revolute joints, as a table of standard DH parameters.

    Parameters
    ----------
    a : sequence of float, length N
        Link lengths a_i, mm.
    alpha : sequence of float, length N
        Link twists alpha_i, degrees.
    d : sequence of float, length N
        Link offsets d_i, mm.
    offset : sequence of float, length N, optional
        Joint-angle offsets added to q_i, degrees (default zeros).
    name : str
        A label.

    Raises
    ------
    InputError
        If the columns have different lengths, are empty or contain non-finite values.
    """

    a: tuple[float, ...]
    alpha: tuple[float, ...]
    d: tuple[float, ...]
    offset: tuple[float, ...] | None = None
    name: str = field(default="")

    def __post_init__(self) -> None:
        a = _as_param_tuple("a", self.a)
        if not a:
            raise InputError("robot.a is empty; a robot needs at least 1 joint")
        cols = {"a": a}
        for name in ("alpha", "d", "offset"):
            value = getattr(self, name)
            if name == "offset" and value is None:
                value = (0.0,) * len(a)
            col = _as_param_tuple(name, value)
            if len(col) != len(a):
                raise InputError(f"robot.{name} has {len(col)} entries but robot.a has {len(a)}")
            cols[name] = col
        for name, col in cols.items():
            object.__setattr__(self, name, col)
        object.__setattr__(self, "name", str(self.name))

    @property
    def n_joints(self) -> int:
        """Number of joints N."""
        return len(self.a)

    @property
    def has_dynamics(self) -> bool:
        """False: a DH table has no masses (torques need a ``jerklib.urdf.UrdfRobot``)."""
        return False

    @property
    def reach(self) -> float:
        """An upper bound of the distance from the base to the tool, sum of |a_i| + |d_i|, mm."""
        return float(np.sum(np.abs(self.a)) + np.sum(np.abs(self.d)))


PAPER_ROBOT = Robot(
    a=(40.0, 280.0, 70.0, 0.0, 0.0, 0.0),
    alpha=(90.0, 0.0, 90.0, -90.0, 90.0, 0.0),
    d=(335.0, 0.0, 0.0, 313.0, 0.0, 0.0),
    name="paper Table 7",
)


def check_joint_angles(robot: Robot, q) -> tuple[np.ndarray, bool]:
    """``q`` (degrees, shape (M, N) or (N,)) checked against ``robot`` (a ``Robot`` or
    ``jerklib.urdf.UrdfRobot``): as float (M, N), and whether the input was 1-D. Raises
    ``InputError`` naming the problem (type, shape, joint count, a non-finite entry)."""
    if not isinstance(robot, Robot | UrdfRobot):
        raise InputError("robot must be a jerklib.kinematics.Robot or jerklib.urdf.UrdfRobot, "
                         f"got {type(robot).__name__}")
    try:
        arr = np.asarray(q, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"q must be an array of joint angles in degrees ({exc})") from None
    n = robot.n_joints
    if arr.ndim not in (1, 2):
        raise InputError(f"q must have shape (M, {n}) or ({n},), got shape {arr.shape}")
    if arr.shape[-1] != n:
        raise InputError(
            f"q has {arr.shape[-1]} joint values per configuration but the robot has {n} joints"
        )
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        where = tuple(int(i) for i in bad[0])
        raise InputError(f"q contains a non-finite value at index {where}")
    single = arr.ndim == 1
    return arr.reshape(-1, n), single


def _fk_rad(robot: Robot, theta: np.ndarray) -> np.ndarray:
    """FK on validated joint angles in radians (offsets included), (M, N) -> (M, N+1, 4, 4)."""
    m, n = theta.shape
    ct, st = np.cos(theta), np.sin(theta)
    alpha = np.radians(robot.alpha)
    ca, sa = np.cos(alpha), np.sin(alpha)
    # Exact zeros for the usual multiples of 90 deg keep printed frames clean.
    ca[np.abs(ca) < 1e-15] = 0.0
    sa[np.abs(sa) < 1e-15] = 0.0
    a, d = np.asarray(robot.a), np.asarray(robot.d)
    links = np.zeros((m, n, 4, 4))
    links[..., 0, 0] = ct
    links[..., 0, 1] = -st * ca
    links[..., 0, 2] = st * sa
    links[..., 0, 3] = a * ct
    links[..., 1, 0] = st
    links[..., 1, 1] = ct * ca
    links[..., 1, 2] = -ct * sa
    links[..., 1, 3] = a * st
    links[..., 2, 1] = sa
    links[..., 2, 2] = ca
    links[..., 2, 3] = d
    links[..., 3, 3] = 1.0
    frames = np.empty((m, n + 1, 4, 4))
    frames[:, 0] = np.eye(4)
    for i in range(n):  # loop over joints only; vectorized over the M configurations
        frames[:, i + 1] = frames[:, i] @ links[:, i]
    return frames


def fk(robot: Robot, q) -> np.ndarray:
    """Forward kinematics: the base frame and every link frame.

    Parameters
    ----------
    robot : Robot or UrdfRobot
        The DH model (N joints), or a URDF robot.
    q : array_like, shape (M, N) or (N,)
        Joint angles, degrees.

    Returns
    -------
    frames : ndarray, shape (M, N+1, 4, 4), or (N+1, 4, 4) for 1-D ``q``
        ``frames[:, 0]`` is the base (identity), ``frames[:, i]`` the frame of link i and
        ``frames[:, N]`` the tool pose; translations in mm. For a ``UrdfRobot`` shape
        (M, N+2, 4, 4): the base, the frame of joint i at ``frames[:, i]``, the tip last.

    Raises
    ------
    InputError
        If ``q`` has the wrong shape or non-finite values.
    """
    q2, single = check_joint_angles(robot, q)
    if isinstance(robot, UrdfRobot):
        frames = robot._frames(np.radians(q2))
    else:
        frames = _fk_rad(robot, np.radians(q2 + np.asarray(robot.offset)))
    return frames[0] if single else frames


def tool_pose(robot: Robot, q) -> np.ndarray:
    """Tool pose (last frame of ``fk``).

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (M, N) or (N,)
        Joint angles, degrees.

    Returns
    -------
    pose : ndarray, shape (M, 4, 4), or (4, 4) for 1-D ``q``
        Homogeneous transform of the tool in the base frame, mm.
    """
    return fk(robot, q)[..., -1, :, :]


def joint_positions(robot: Robot, q) -> np.ndarray:
    """Origins of the base and link frames, to draw the arm as a line strip: for ``q`` of
    shape (M, N) (or (N,)), degrees, positions of shape (M, N+1, 3) (or (N+1, 3)) in mm, base
    first and tool last."""
    return fk(robot, q)[..., :3, 3]


def _check_pose(pose, name: str = "pose") -> np.ndarray:
    try:
        arr = np.asarray(pose, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a 4x4 homogeneous transform ({exc})") from None
    if arr.shape != (4, 4):
        raise InputError(f"{name} must have shape (4, 4), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains non-finite values")
    if not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
        raise InputError(f"{name} last row must be [0, 0, 0, 1], got {arr[3].tolist()}")
    r = arr[:3, :3]
    dev = float(np.max(np.abs(r.T @ r - np.eye(3))))
    if dev > 1e-6 or np.linalg.det(r) <= 0:
        raise InputError(f"{name} rotation is not a proper rotation (|R^T R - I| = {dev:.2e})")
    return arr


@dataclass(frozen=True)
class IKResult:
    """Outcome of one IK solve.

    Attributes
    ----------
    q : ndarray, shape (N,)
        Solution, degrees, each angle within 180 deg of the seed.
    position_error : float
        |p(q) - p*|, mm.
    orientation_error : float
        Angle of R(q) R*^T, rad.
    nfev : int
        Residual evaluations used by the solver.
    """

    q: np.ndarray
    position_error: float
    orientation_error: float
    nfev: int


def ik_solve(
    robot: Robot,
    pose,
    seed,
    *,
    position_tol: float = 1e-6,
    orientation_tol: float = 1e-9,
    max_nfev: int = 200,
) -> IKResult:
    """Numerical inverse kinematics of one tool pose, with diagnostics.

    Parameters
    ----------
    robot : Robot or UrdfRobot
        The DH model (N joints), or a URDF robot (pinocchio's frame Jacobian).
    pose : array_like, shape (4, 4)
        Target tool pose in the base frame, translation in mm.
    seed : array_like, shape (N,)
        Starting configuration, degrees.
    position_tol : float
        Accepted position error, mm.
    orientation_tol : float
        Accepted orientation error, rad.
    max_nfev : int
        Budget of residual evaluations for Levenberg-Marquardt.

    Returns
    -------
    IKResult

    Raises
    ------
    UnreachablePoseError
        If the tolerances are not met (the pose is outside the workspace or not reachable from
        this seed); the exception carries the residual and the best configuration.
    InputError
        On malformed ``pose`` or ``seed``.
    """
    target = _check_pose(pose)
    q0, single = check_joint_angles(robot, seed)
    if not single:
        raise InputError(f"seed must have shape ({robot.n_joints},), got {np.shape(seed)}")
    p_t, r_t = target[:3, 3], target[:3, :3]
    scale = max(robot.reach, 1.0)  # mm per rad for the orientation residual

    cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def pose_jacobian(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = _pose_jacobian(robot, x)
        return cache[key]

    def residual(x: np.ndarray) -> np.ndarray:
        f = pose_jacobian(x)[0]
        rot = Rotation.from_matrix(f[:3, :3] @ r_t.T).as_rotvec()
        return np.concatenate([f[:3, 3] - p_t, scale * rot])

    def jacobian(x: np.ndarray) -> np.ndarray:
        J = pose_jacobian(x)[1]
        return np.concatenate([J[:3], scale * J[3:]])

    x0 = np.radians(q0[0])
    sol = least_squares(
        residual,
        x0,
        jac=jacobian,
        method="lm",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=max_nfev,
    )
    x = sol.x
    r = residual(x)
    pos_err = float(np.linalg.norm(r[:3]))
    ori_err = float(np.linalg.norm(r[3:]) / scale)
    # Closest equivalent angles to the seed: wrap x - x0 into [-pi, pi).
    x = x0 + (x - x0 + math.pi) % (2 * math.pi) - math.pi
    q = np.degrees(x)
    if not (pos_err <= position_tol and ori_err <= orientation_tol):
        raise UnreachablePoseError(
            f"IK did not reach the pose from the seed: position error {pos_err:.3g} mm "
            f"(tolerance {position_tol:g}), orientation error {ori_err:.3g} rad "
            f"(tolerance {orientation_tol:g}); the pose is likely outside the workspace",
            pos_err,
            ori_err,
            q,
        )
    return IKResult(q=q, position_error=pos_err, orientation_error=ori_err, nfev=int(sol.nfev))


def _pose_jacobian(robot, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tool pose (4, 4), mm, and geometric Jacobian (6, N) (linear mm/rad, then angular) at
    joint angles ``x`` (N,) in rad, offsets not included."""
    if isinstance(robot, UrdfRobot):
        return robot._pose_jacobian(x)
    f = _fk_rad(robot, (x + np.radians(robot.offset))[None])[0]
    # Geometric Jacobian: joint i turns about z of frame i-1 through its origin.
    z, o = f[:-1, :3, 2], f[:-1, :3, 3]
    return f[-1], np.concatenate([np.cross(z, f[-1, :3, 3] - o).T, z.T])


def ik(robot: Robot, pose, seed, **kwargs) -> np.ndarray:
    """Numerical inverse kinematics of one tool pose from a seed configuration.

    Parameters
    ----------
    robot : Robot
        The DH model (N joints).
    pose : array_like, shape (4, 4)
        Target tool pose, translation in mm.
    seed : array_like, shape (N,)
        Starting configuration, degrees.
    **kwargs
        ``position_tol`` (mm), ``orientation_tol`` (rad), ``max_nfev``: see ``ik_solve``.

    Returns
    -------
    q : ndarray, shape (N,)
        Joint angles, degrees, each within 180 deg of the seed.

    Raises
    ------
    UnreachablePoseError
        If the pose is not reached within tolerance.
    """
    return ik_solve(robot, pose, seed, **kwargs).q


def ik_path(robot: Robot, poses, seed, **kwargs) -> np.ndarray:
    """IK along a path of tool poses, each solve seeded with the previous solution.

    This is the paper's Cartesian-to-joint step (via points in Cartesian space to Table 8).

    Parameters
    ----------
    robot : Robot
    poses : array_like, shape (M, 4, 4)
        Tool poses in order, mm.
    seed : array_like, shape (N,)
        Seed of the first solve, degrees.
    **kwargs
        Tolerances, see ``ik_solve``.

    Returns
    -------
    q : ndarray, shape (M, N)
        Joint angles, degrees.

    Raises
    ------
    UnreachablePoseError
        Naming the index of the first pose that is not reached.
    """
    arr = np.asarray(poses, dtype=float)
    if arr.ndim != 3 or arr.shape[1:] != (4, 4):
        raise InputError(f"poses must have shape (M, 4, 4), got shape {arr.shape}")
    out = np.empty((arr.shape[0], robot.n_joints))
    current = seed
    for k, pose in enumerate(arr):
        try:
            current = ik(robot, pose, current, **kwargs)
        except UnreachablePoseError as exc:
            raise UnreachablePoseError(
                f"poses[{k}]: {exc}", exc.position_error, exc.orientation_error, exc.q
            ) from None
        except InputError as exc:
            raise InputError(f"poses[{k}]: {exc}") from None
        out[k] = current
    return out
