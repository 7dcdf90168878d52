"""Rerun logging of sampled joint motions, the arm in 3D and optimizer convergence.

One call of ``record`` writes one ``.rrd`` file (Rerun SDK 0.41) with, for every motion ``name``:

- ``/{name}/joints/q{j}/{kind}``: joint j's angle, velocity, acceleration and jerk
  (``kind`` = position, velocity, acceleration, jerk; degrees and seconds) as ``Scalars`` on the
  ``time`` timeline (a duration timeline, seconds), sent column-wise with ``send_columns``;
- ``/{name}/joints/q{j}/{kind}_limit``: the limit as two constant series (+limit, -limit) when
  ``limits`` gives it (drawn from the first to the last sample); for ``position``, the range's
  max and min;
- ``/{name}/arm/links`` (``LineStrips3D``, base to tool through every joint origin),
  ``/{name}/arm/frames/f{i}`` (``Transform3D`` + ``TransformAxes3D``, i = 0 base .. N tool) and
  ``/{name}/arm/trail`` (the tool's path so far, a growing ``LineStrips3D``) when a robot is
  given; positions in mm, z up. The arm is drawn at most ``max_arm_frames`` times, evenly spread
  over the samples: the trail of frame k holds k points, so its size grows quadratically.

and ``/convergence/{label}``: best-so-far objective per iteration on the ``iteration`` sequence
timeline. A default blueprint (one plot per derivative, a 3D view per motion, the convergence
plot) is stored with the recording.

The file is written to a temporary sibling and renamed once the stream is flushed and
disconnected (which writes the RRD footer), so a failed call leaves no partial file.
Rerun's strict mode is switched on for the duration of the call (and restored), so a logging
problem raises instead of being printed as a warning and silently dropped.
Rerun is imported lazily: the numerical core does not depend on it.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from jerklib.errors import InputError
from jerklib.kinematics import Robot, fk
from jerklib.limits import KINDS as KINDS_LIMITED
from jerklib.motion import Motion
from jerklib.validation import finite_array

__all__ = ["KINDS", "Motion", "record", "record_plan"]

# Motion field -> entity name, and the derivative symbol used in series names.
KINDS = {"q": "position", "dq": "velocity", "ddq": "acceleration", "dddq": "jerk"}
_PRIME = {"q": "", "dq": "'", "ddq": "''", "dddq": "'''"}
_LIMIT_KEYS = (*KINDS_LIMITED, "position")
_NAME_RE = re.compile(r"^[A-Za-z0-9_.\-]+$")
# Joint colours (Tableau 10), limits grey.
_PALETTE = [
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
    (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207),
]  # fmt: skip
_LIMIT_COLOR = (150, 150, 150)


def _check_name(name: str, what: str) -> str:
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise InputError(
            f"{what} name {name!r} must be non-empty letters, digits, '_', '-' or '.' "
            "(it becomes an entity path)"
        )
    return name


def _check_limits(limits, n: int) -> dict[str, np.ndarray]:
    if limits is None:
        return {}
    if not isinstance(limits, Mapping):
        raise InputError(
            "limits must be a mapping of 'velocity', 'acceleration', 'jerk' to arrays"
        )
    unknown = sorted(set(limits) - set(_LIMIT_KEYS))
    if unknown:
        raise InputError(f"limits has unknown key(s) {unknown}; expected {list(_LIMIT_KEYS)}")
    out = {}
    for key, value in limits.items():
        if key == "position":  # [min, max] per joint
            arr = finite_array(value, "limits.position", ndim=2)
            if arr.shape != (n, 2) or np.any(arr[:, 0] >= arr[:, 1]):
                raise InputError(f"limits.position must be {n} pairs [min, max] with min < max, "
                                 f"got shape {arr.shape}")
            out[key] = arr
            continue
        arr = finite_array(value, f"limits.{key}", ndim=1)
        if arr.size != n:
            raise InputError(
                f"limits.{key} has {arr.size} entries but the motions have {n} joints"
            )
        if np.any(arr <= 0):
            raise InputError(f"limits.{key} must be positive")
        out[key] = arr
    return out


def _check_convergence(convergence) -> dict[str, np.ndarray]:
    if convergence is None:
        return {}
    if isinstance(convergence, Mapping):
        items = convergence.items()
    else:
        items = [("best", convergence)]
    out = {}
    for label, curve in items:
        _check_name(label, "convergence")
        arr = finite_array(curve, f"convergence[{label!r}]", ndim=1)
        if arr.size == 0:
            raise InputError(f"convergence[{label!r}] is empty")
        out[label] = arr
    return out


def _time_column(rr, t: np.ndarray):
    # Round to whole nanoseconds ourselves (rerun truncates float seconds * 1e9).
    ns = np.round(t * 1e9).astype(np.int64).astype("timedelta64[ns]")
    return rr.TimeColumn("time", duration=ns)


def _log_joints(rr, rec, name: str, motion: Motion, limits: dict[str, np.ndarray]) -> None:
    time = _time_column(rr, motion.t)
    ends = _time_column(rr, motion.t[[0, -1]] if motion.t.size > 1 else motion.t)
    for j in range(motion.n_joints):
        color = _PALETTE[j % len(_PALETTE)]
        for key, kind in KINDS.items():
            path = f"/{name}/joints/q{j + 1}/{kind}"
            rec.log(path, rr.SeriesLines(names=f"q{j + 1}{_PRIME[key]}", colors=color), static=True)
            rec.send_columns(
                path, indexes=[time], columns=rr.Scalars.columns(scalars=getattr(motion, key)[:, j])
            )
            if kind in limits:
                lim = limits[kind][j]
                if np.ndim(lim):  # a position range [min, max]
                    values = np.tile(lim[::-1], (len(ends.times), 1))
                    names = [f"max {kind} limit q{j + 1}", f"min {kind} limit q{j + 1}"]
                else:
                    values = np.tile([lim, -lim], (len(ends.times), 1))
                    names = [f"+{kind} limit q{j + 1}", f"-{kind} limit q{j + 1}"]
                rec.log(
                    f"{path}_limit",
                    rr.SeriesLines(
                        names=names,
                        colors=[_LIMIT_COLOR] * 2,
                        widths=1.0,
                    ),
                    static=True,
                )
                rec.send_columns(
                    f"{path}_limit", indexes=[ends], columns=rr.Scalars.columns(scalars=values)
                )


def _log_arm(rr, rec, name: str, motion: Motion, robot: Robot, max_frames: int) -> None:
    m = motion.t.size
    idx = np.unique(np.linspace(0, m - 1, min(m, max_frames)).round().astype(int))
    frames = fk(robot, motion.q[idx])  # (K, N+1, 4, 4), mm
    time = _time_column(rr, motion.t[idx])
    base = f"/{name}/arm"
    rec.log(base, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    points = frames[:, :, :3, 3]
    rec.log(
        f"{base}/links", rr.LineStrips3D.from_fields(radii=4.0, colors=(80, 80, 80)), static=True
    )
    rec.send_columns(
        f"{base}/links", indexes=[time], columns=rr.LineStrips3D.columns(strips=list(points))
    )
    axis = 0.08 * max(robot.reach, 1.0)
    for i in range(frames.shape[1]):
        path = f"{base}/frames/f{i}"
        rec.log(path, rr.TransformAxes3D(axis_length=axis), static=True)
        rec.send_columns(
            path,
            indexes=[time],
            columns=rr.Transform3D.columns(
                translation=frames[:, i, :3, 3], mat3x3=frames[:, i, :3, :3]
            ),
        )
    tool = points[:, -1]
    rec.log(
        f"{base}/trail", rr.LineStrips3D.from_fields(radii=1.5, colors=(214, 39, 40)), static=True
    )
    rec.send_columns(
        f"{base}/trail",
        indexes=[time],
        columns=rr.LineStrips3D.columns(strips=[tool[: k + 1] for k in range(len(idx))]),
    )


def _blueprint(
    rrb, names: list[str], n: int, with_limits: set[str], with_arm: bool, curves: list[str]
):
    tabs = []
    for name in names:
        plots = []
        for kind in KINDS.values():
            contents = [f"+ /{name}/joints/q{j + 1}/{kind}" for j in range(n)]
            if kind in with_limits:
                contents += [f"+ /{name}/joints/q{j + 1}/{kind}_limit" for j in range(n)]
            plots.append(
                rrb.TimeSeriesView(
                    origin=f"/{name}/joints", contents=contents, name=f"{name}: {kind}"
                )
            )
        grid = rrb.Grid(*plots, grid_columns=2)
        if with_arm:
            tabs.append(
                rrb.Horizontal(
                    grid, rrb.Spatial3DView(origin=f"/{name}/arm", name=f"{name}: arm"), name=name
                )
            )
        else:
            tabs.append(rrb.Vertical(grid, name=name))
    if curves:
        tabs.append(rrb.TimeSeriesView(origin="/convergence", name="convergence"))
    return rrb.Blueprint(rrb.Tabs(*tabs), rrb.TimePanel(timeline="time"), collapse_panels=False)


def record(
    path: str | os.PathLike,
    motions: Mapping[str, Motion | Mapping],
    robot: Robot | None = None,
    limits: Mapping[str, np.ndarray] | None = None,
    convergence=None,
    application_id: str = "jerklib",
    *,
    max_arm_frames: int = 500,
    recording_id: str | None = None,
) -> Path:
    """Write motions (and optionally the arm and the convergence) to one Rerun ``.rrd`` file.

    Parameters
    ----------
    path : str or os.PathLike
        Output file; its folder is created if needed. Replaced atomically.
    motions : mapping of str to Motion (or to a mapping with keys t, q, dq, ddq, dddq)
        Each motion becomes the entity tree ``/{name}/...``; names are letters, digits,
        ``_``, ``-``, ``.``. All motions have the same number of joints N.
    robot : Robot, optional
        If given (with N joints), the arm is drawn from FK of ``q`` under ``/{name}/arm``.
    limits : mapping, optional
        ``{'velocity': (N,), 'acceleration': (N,), 'jerk': (N,)}`` (any subset), positive,
        deg/s^k; drawn as constant +-limit lines next to the matching series; and
        ``'position': (N, 2)``, ``[min, max]`` per joint (deg), drawn as two lines.
    convergence : array_like, shape (iterations,), or mapping of str to such arrays, optional
        Best-so-far objective per iteration, logged at ``/convergence/best`` (or
        ``/convergence/{label}`` per mapping entry) on the ``iteration`` timeline.
    application_id : str
        Rerun application id.
    max_arm_frames : int
        At most this many arm poses (evenly spread over the samples) are drawn per motion.
    recording_id : str, optional
        Rerun recording id (random by default); fix it for reproducible files.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    InputError
        On inconsistent input (checked before anything is written).
    """
    import rerun as rr
    import rerun.blueprint as rrb

    if not isinstance(motions, Mapping) or not motions:
        raise InputError("motions must be a non-empty mapping of name to Motion")
    checked: dict[str, Motion] = {}
    for name, motion in motions.items():
        _check_name(name, "motion")
        if isinstance(motion, Motion):
            checked[name] = motion
        elif isinstance(motion, Mapping):
            try:
                checked[name] = Motion.from_mapping(motion)
            except InputError as exc:
                raise InputError(f"motions[{name!r}]: {exc}") from None
        else:
            raise InputError(
                f"motions[{name!r}] must be a Motion or a mapping, got {type(motion).__name__}"
            )
    sizes = {name: m.n_joints for name, m in checked.items()}
    n = next(iter(sizes.values()))
    if len(set(sizes.values())) > 1:
        raise InputError(f"motions have different numbers of joints: {sizes}")
    if robot is not None:
        if not isinstance(robot, Robot):
            raise InputError(
                f"robot must be a jerklib.kinematics.Robot, got {type(robot).__name__}"
            )
        if robot.n_joints != n:
            raise InputError(f"robot has {robot.n_joints} joints but the motions have {n}")
    lims = _check_limits(limits, n)
    curves = _check_convergence(convergence)
    if int(max_arm_frames) < 1:
        raise InputError(f"max_arm_frames must be at least 1, got {max_arm_frames}")

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    os.chmod(tmp, 0o644)  # mkstemp creates 0600; a recording is an ordinary output file
    strict = rr.strict_mode()
    rr.set_strict_mode(True)  # raise instead of warning, so errors abort the write
    rec = rr.RecordingStream(application_id, recording_id=recording_id)
    try:
        blueprint = _blueprint(rrb, list(checked), n, set(lims), robot is not None, list(curves))
        rec.save(tmp, default_blueprint=blueprint)
        for name, motion in checked.items():
            _log_joints(rr, rec, name, motion, lims)
            if robot is not None:
                _log_arm(rr, rec, name, motion, robot, int(max_arm_frames))
        for label, curve in curves.items():
            rec.log(f"/convergence/{label}", rr.SeriesLines(names=label), static=True)
            rec.send_columns(
                f"/convergence/{label}",
                indexes=[rr.TimeColumn("iteration", sequence=np.arange(curve.size))],
                columns=rr.Scalars.columns(scalars=curve),
            )
        rec.flush()
        rec.disconnect()  # closes the file and writes the footer
        os.replace(tmp, path)
    except BaseException:
        rec.disconnect()
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        rr.set_strict_mode(strict)
    return path


def record_plan(path, case, result, before=None, baselines=None, rate: float = 100.0) -> Path:
    """The recording of ``jerklib plan``: the unoptimized, optimized and TOPP-RA motions, the
    arm, the limits and the convergence curve.

    Parameters
    ----------
    path : str or os.PathLike
    case : jerklib.case.Case
    result : jerklib.planning.PlanResult
    before : jerklib.evaluation.Evaluation, optional
        The case's unoptimized timing.
    baselines : jerklib.baselines.Baselines, optional
    rate : float
        Sampling rate of the spline motions, Hz.
    """
    motions = {}
    if before is not None:
        motions["unoptimized"] = before.trajectory.sample(rate)
    motions["optimized"] = result.evaluation.trajectory.sample(rate)
    toppra = baselines.get("toppra") if baselines is not None else None
    if toppra is not None and toppra.motion is not None:
        motions["toppra"] = toppra.motion.resampled(rate)
    return record(path, motions, robot=case.robot, limits=case.limits.as_dict(),
                  convergence=None if result.optimizer is None else result.optimizer.history,
                  recording_id="jerklib-plan")
