"""URDF robots through pinocchio: the model as data, batched FK, Jacobians and inverse dynamics.

A ``UrdfRobot`` is a URDF file, the name of the tool frame (``tip``) and optionally of a base
frame and a payload; it stands beside the DH ``jerklib.kinematics.Robot`` and the functions of
``jerklib.kinematics`` (``fk``, ``tool_pose``, ``joint_positions``, ``ik_solve``, ``ik_path``)
take either. It holds no joint state: the pinocchio model built from the file is a cache of the
data, every function takes the configuration explicitly.

Conventions
-----------
- The planned joints are the movable joints on the chain from the base frame (default: the
  model's root) to the tip, in that order; every other joint of the URDF is locked at
  pinocchio's neutral configuration (Panda: the two finger joints, closed). Their links'
  masses still count in the dynamics.
- Joints must be revolute (URDF ``revolute`` or ``continuous``); prismatic and multi-DoF joints
  are refused (jerklib plans angles in degrees).
- Units: degrees, deg/s, deg/s² and millimetres at the interface, as in the rest of jerklib;
  pinocchio works in radians and metres, and the conversion happens only in this module
  (``_config``, ``_to_mm``) and in ``jerklib.dynamics``. Torques are N·m, masses kg.
- ``fk`` gives N + 2 frames: the base (identity), the frame of each planned joint (where its
  axis is, after its motion) and the tip. A DH table gives N + 1 (its link frames); both end
  with the tool.
- The URDF's joint limits become ``position_limits`` (deg), ``velocity_limits`` (deg/s) and
  ``effort_limits`` (N·m); a limit that is missing, zero or beyond 1e10 for some joint is
  ``None`` for all (the case must then give it). A URDF has no acceleration or jerk limits.

Robots of ``example-robot-data`` by name (``UrdfRobot.example("ur5")``): version 6 ships only
the URDFs and meshes, under ``cmeel.prefix/share/example-robot-data/robots/`` of the
package's installation; the folder is found through ``importlib.metadata`` (the installed
distribution's files), and ``EXAMPLE_ROBOTS`` names the file and the default tip.

pinocchio (the ``pin`` package) is imported on first use; without it every entry point raises
``InputError`` "... needs the robots extra: pip install -e '.[robots]'".
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from jerklib import resources
from jerklib.errors import InputError
from jerklib.validation import finite_array

__all__ = ["EXAMPLE_ROBOTS", "EXTRA", "UrdfRobot", "example_robots_dir", "frame_jacobian",
           "pinocchio"]

EXTRA = "pip install -e '.[robots]'"
EXAMPLE_ROBOTS = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand_tcp"),
}
"""Name -> (URDF path below the package's ``robots`` folder, default tip frame)."""
_SHARE = "cmeel.prefix/share/example-robot-data/robots"
MAX_URDF_BYTES = 64 * 2**20
"""The largest URDF file read (a URDF with its meshes referenced is a few hundred kB)."""
PAYLOAD_MASS_MAX = 1e4  # kg
LENGTH_MAX = 1e6  # mm: the largest |payload_com| entry
_ABSENT = 1e10  # a URDF limit at or above this (or zero, or not finite) counts as not given


def pinocchio(what: str = "a URDF robot"):
    """The ``pinocchio`` module, or ``InputError`` naming the extra to install."""
    try:
        import pinocchio as pin
    except ImportError:
        raise InputError(f"{what} needs the robots extra: {EXTRA}") from None
    return pin


def example_robots_dir() -> Path:
    """The ``robots`` folder of the installed ``example-robot-data`` (version 6 layout)."""
    import importlib.metadata as md

    try:
        dist = md.distribution("example-robot-data")
    except md.PackageNotFoundError:
        raise InputError(f"[robot] example needs the robots extra: {EXTRA}") from None
    folder = Path(dist.locate_file(_SHARE))
    if not folder.is_dir():
        raise InputError(f"example-robot-data {dist.version} has no folder {_SHARE} (jerklib "
                         "reads the version 6 layout)")
    return folder


def _name(value, label: str, allow_empty: bool = False) -> str:
    if not isinstance(value, str) or (not allow_empty and not value.strip()):
        raise InputError(f"{label} must be a frame name (a non-empty string), got "
                         f"{value!r}"[:200])
    return value


def _absent(x: np.ndarray) -> bool:
    return bool(np.any(~np.isfinite(x) | (np.abs(x) >= _ABSENT)))


@dataclass(frozen=True, eq=False)
class UrdfRobot:
    """A serial chain of revolute joints read from a URDF file by pinocchio.

    Parameters
    ----------
    urdf : str or Path
        The URDF file.
    tip : str
        The tool frame (a link or frame name of the URDF, e.g. ``tool0``).
    base : str, optional
        The frame the tool pose is expressed in (default: the model's root); it must lie
        above the tip, and the joints above it are locked too (a sub-chain).
    payload_mass : float
        A point mass at the tool, kg, in [0, ``PAYLOAD_MASS_MAX``] (default 0).
    payload_com : sequence of 3 float
        Its position in the tip frame, mm.
    name : str
        A label.

    Attributes
    ----------
    n_joints : int
    joint_names : tuple of str, length N
    position_limits : ndarray, shape (N, 2), or None
        The URDF's ``[lower, upper]``, deg (None when a joint has none, e.g. continuous).
    velocity_limits, effort_limits : ndarray, shape (N,), or None
        deg/s and N·m.
    reach : float
        An upper bound of the base-to-tool distance, mm.

    Raises
    ------
    InputError
        Naming the field (``[robot] tip``, ...): a missing or unreadable file, an unknown
        frame, a joint that is not revolute, a payload out of range; or the robots extra.
    """

    urdf: str
    tip: str
    base: str = ""
    payload_mass: float = 0.0
    payload_com: tuple = (0.0, 0.0, 0.0)
    name: str = field(default="")

    def __post_init__(self) -> None:
        pin = pinocchio()
        if not isinstance(self.urdf, str | Path) or not str(self.urdf).strip():
            raise InputError(f"[robot] urdf must be a file name, got {self.urdf!r}"[:200])
        path = Path(self.urdf)
        if not path.is_file():
            what = "is a directory" if path.is_dir() else "no such file"
            raise InputError(f"[robot] urdf {path}: {what}, expected a URDF file")
        if path.stat().st_size > MAX_URDF_BYTES:
            raise InputError(f"[robot] urdf {path}: larger than {MAX_URDF_BYTES >> 20} MiB")
        tip = _name(self.tip, "[robot] tip")
        base = _name(self.base, "[robot] base", allow_empty=True)
        mass = self.payload_mass
        if isinstance(mass, bool) or not isinstance(mass, int | float | np.number) \
                or not math.isfinite(mass) or not 0 <= mass <= PAYLOAD_MASS_MAX:
            raise InputError(f"[robot] payload_mass must be a number of kg in [0, "
                             f"{PAYLOAD_MASS_MAX:g}], got {mass!r}"[:200])
        com = finite_array(self.payload_com, "[robot] payload_com", ndim=1, size=3)
        if np.abs(com).max() > LENGTH_MAX:
            raise InputError(f"[robot] payload_com must lie within ±{LENGTH_MAX:g} mm")
        with _stderr_captured() as said:
            try:
                full = pin.buildModelFromUrdf(str(path))
            except Exception as exc:  # pinocchio raises ValueError or RuntimeError
                full, error = None, exc
        if full is None:
            lines = [ln.strip() for ln in said.text.splitlines() if ln.strip()]
            lines += str(error).strip().splitlines() or [type(error).__name__]
            raise InputError(f"[robot] urdf {path}: not a URDF pinocchio can read "
                             f"({lines[0][:160]})") from None
        frames = [f.name for f in full.frames]
        for key, frame in (("tip", tip), ("base", base)):
            if frame and not full.existFrame(frame):
                close = difflib.get_close_matches(frame, frames, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise InputError(f"[robot] {key} {frame!r} is not a frame of {path.name}{hint}"
                                 f"; frames: {', '.join(frames[1:12])}"[:300])
        chain = self._chain(full, tip, base, path)
        locked = [j for j in range(1, full.njoints) if j not in chain]
        model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
        tip_id = model.getFrameId(tip)
        if mass > 0:  # a point mass at payload_com of the tip frame
            frame = model.frames[tip_id]
            lever = frame.placement.act(com / 1000.0)
            model.appendBodyToJoint(frame.parentJoint, pin.Inertia(float(mass), lever,
                                                                    np.zeros((3, 3))),
                                    pin.SE3.Identity())
        data = model.createData()
        q0 = pin.neutral(model)
        pin.framesForwardKinematics(model, data, q0)
        base_pose = data.oMf[model.getFrameId(base)].homogeneous if base else np.eye(4)
        nq = np.array([model.joints[j].nq for j in range(1, model.njoints)])
        idx_q = np.array([model.joints[j].idx_q for j in range(1, model.njoints)])
        lower = np.array([model.lowerPositionLimit[i] for i in idx_q])
        upper = np.array([model.upperPositionLimit[i] for i in idx_q])
        position = None
        if np.all(nq == 1) and not _absent(np.r_[lower, upper]) and np.all(lower < upper):
            position = np.degrees(np.stack([lower, upper], axis=1))
            if np.abs(position).max() > resources.ANGLE_MAX:
                position = None
        velocity = np.degrees(np.array(model.velocityLimit, dtype=float))
        effort = np.array(model.effortLimit, dtype=float)
        reach = sum(float(np.linalg.norm(model.jointPlacements[j].translation))
                    for j in range(1, model.njoints))
        reach += float(np.linalg.norm(model.frames[tip_id].placement.translation))
        reach += float(np.linalg.norm(com)) / 1000.0
        for key, value in (("urdf", str(path)), ("tip", tip), ("base", base),
                           ("payload_mass", float(mass)),
                           ("payload_com", tuple(float(c) for c in com)),
                           ("name", str(self.name)),
                           ("joint_names", tuple(model.names[1:])),
                           ("position_limits", _frozen(position)),
                           ("velocity_limits", None if _absent(velocity) or np.any(velocity <= 0)
                            else _frozen(velocity)),
                           ("effort_limits", None if _absent(effort) or np.any(effort <= 0)
                            else _frozen(effort)),
                           ("reach", 1000.0 * reach),
                           ("_model", model), ("_data", data), ("_tip_id", tip_id),
                           ("_base_inverse", np.linalg.inv(base_pose)),
                           ("_nq", nq), ("_idx_q", idx_q), ("_pool", None)):
            object.__setattr__(self, key, value)

    @staticmethod
    def _chain(model, tip: str, base: str, path: Path) -> list[int]:
        """Joint ids from below the base frame to the tip, root first; every one revolute."""
        start = model.frames[model.getFrameId(base)].parentJoint if base else 0
        chain, j = [], model.frames[model.getFrameId(tip)].parentJoint
        while j != start:
            if j == 0:
                raise InputError(f"[robot] base {base!r} is not on the chain from the root of "
                                 f"{path.name} to the tip {tip!r}")
            chain.append(j)
            j = model.parents[j]
        chain.reverse()
        if not chain:
            raise InputError(f"[robot] tip {tip!r}: no movable joint between the base and the "
                             f"tip in {path.name}")
        for j in chain:
            joint = model.joints[j]
            kind = joint.shortname()
            if joint.nv != 1 or not kind.startswith(("JointModelR", "JointModelRevolute")):
                raise InputError(f"[robot] urdf {path.name}: joint {model.names[j]!r} is "
                                 f"{kind.removeprefix('JointModel')}; jerklib plans revolute "
                                 "joints only (angles in degrees)")
        return chain

    @classmethod
    def example(cls, name: str, **kwargs) -> UrdfRobot:
        """A robot of ``example-robot-data`` by name (``EXAMPLE_ROBOTS``); ``kwargs`` as the
        constructor's (``tip`` defaults to the example's)."""
        if name not in EXAMPLE_ROBOTS:
            raise InputError(f"[robot] example {name!r} is unknown; valid: "
                             f"{', '.join(EXAMPLE_ROBOTS)}"[:200])
        file, tip = EXAMPLE_ROBOTS[name]
        kwargs.setdefault("tip", tip)
        kwargs.setdefault("name", f"{name} (example-robot-data)")
        return cls(urdf=str(example_robots_dir() / file), **kwargs)

    def __reduce__(self):  # pickled as its data; the pinocchio model is rebuilt
        return (_rebuild, (self.urdf, self.tip, self.base, self.payload_mass,
                           self.payload_com, self.name))

    @property
    def n_joints(self) -> int:
        """Number of planned joints N."""
        return len(self.joint_names)

    @property
    def has_dynamics(self) -> bool:
        """Always True: a URDF gives the links' inertias (``jerklib.dynamics``)."""
        return True

    def _config(self, theta: np.ndarray) -> np.ndarray:
        """pinocchio configurations (nq, M), Fortran order, from angles (M, N) in rad
        (a continuous joint takes cos and sin)."""
        m = theta.shape[0]
        q = np.empty((self._model.nq, m), order="F")
        one = self._nq == 1
        q[self._idx_q[one]] = theta[:, one].T
        q[self._idx_q[~one]] = np.cos(theta[:, ~one]).T
        q[self._idx_q[~one] + 1] = np.sin(theta[:, ~one]).T
        return q

    def _pose_jacobian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool pose (4, 4), mm, and geometric Jacobian (6, N) (linear mm/rad, angular), in the
        base frame, at one configuration ``x`` (N,) in rad."""
        pin = pinocchio()
        q = self._config(x[None])[:, 0]
        J = pin.computeFrameJacobian(self._model, self._data, q, self._tip_id,
                                     pin.LOCAL_WORLD_ALIGNED)
        pin.updateFramePlacement(self._model, self._data, self._tip_id)
        pose = _to_mm(self._base_inverse @ self._data.oMf[self._tip_id].homogeneous)
        r = self._base_inverse[:3, :3]
        return pose, np.concatenate([1000.0 * r @ J[:3], r @ J[3:]])

    def _frames(self, theta: np.ndarray) -> np.ndarray:
        """FK on validated angles (M, N) in rad: (M, N+2, 4, 4) in the base frame, mm."""
        pin = pinocchio()
        model, data = self._model, self._data
        q = self._config(theta)
        out = np.empty((theta.shape[0], self.n_joints + 2, 4, 4))
        out[:, 0] = np.eye(4)
        for k in range(theta.shape[0]):  # pinocchio has no batched FK: loop over configurations
            pin.forwardKinematics(model, data, q[:, k])
            pin.updateFramePlacement(model, data, self._tip_id)
            for j in range(1, model.njoints):
                out[k, j] = data.oMi[j].homogeneous
            out[k, -1] = data.oMf[self._tip_id].homogeneous
        out[:, 1:] = self._base_inverse @ out[:, 1:]
        return _to_mm(out)

    def _rnea_pool(self):
        if self._pool is None:
            object.__setattr__(self, "_pool", pinocchio().ModelPool(self._model, 1))
        return self._pool


class _stderr_captured:
    """Collect what C++ code writes to file descriptor 2 (urdfdom's parse errors) into
    ``.text`` instead of the terminal, so a bad file gives one line, ours."""

    def __enter__(self):
        import os
        import tempfile

        self.text = ""
        try:
            sys_err = __import__("sys").stderr
            sys_err.flush()
            self._saved = os.dup(2)
        except (OSError, ValueError, AttributeError):
            self._saved = None
            return self
        self._file = tempfile.TemporaryFile()
        os.dup2(self._file.fileno(), 2)
        return self

    def __exit__(self, *exc):
        import os

        if self._saved is not None:
            os.dup2(self._saved, 2)
            os.close(self._saved)
            self._file.seek(0)
            self.text = self._file.read(4096).decode("utf-8", "replace")
            self._file.close()
        return False


def _rebuild(*args) -> UrdfRobot:
    return UrdfRobot(*args)


def _frozen(arr):
    if arr is None:
        return None
    arr = np.array(arr, dtype=float)
    arr.setflags(write=False)
    return arr


def _to_mm(T: np.ndarray) -> np.ndarray:
    """Homogeneous transforms with translations in m -> mm (a copy)."""
    T = np.array(T, dtype=float)
    T[..., :3, 3] *= 1000.0
    return T


def frame_jacobian(robot: UrdfRobot, q) -> np.ndarray:
    """The tip's geometric Jacobian in the base frame.

    Parameters
    ----------
    robot : UrdfRobot
    q : array_like, shape (M, N) or (N,)
        Joint angles, deg.

    Returns
    -------
    J : ndarray, shape (M, 6, N), or (6, N) for 1-D ``q``
        Rows: the tip origin's linear velocity, mm/rad, then the angular velocity, rad/rad
        (pinocchio's ``LOCAL_WORLD_ALIGNED`` frame Jacobian, rotated into the base frame).
    """
    from jerklib.kinematics import check_joint_angles

    q2, single = check_joint_angles(robot, q)
    theta = np.radians(q2)
    J = np.stack([robot._pose_jacobian(x)[1] for x in theta])  # no batched Jacobian in pin
    return J[0] if single else J
