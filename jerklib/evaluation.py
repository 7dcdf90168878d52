"""Evaluating a timing exactly: maxima, jerk integrals, limits check, samples for output."""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from jerklib import resources
from jerklib.case import Case
from jerklib.errors import InputError
from jerklib.kinematics import tool_pose
from jerklib.limits import KINDS
from jerklib.spline import Metrics, Trajectory

__all__ = ["Evaluation", "evaluate", "feasibility", "sample_count",
           "trajectory_csv", "write_trajectory_csv"]

FEASIBILITY_RTOL = 1e-12  # rounding allowance of the exact check (relative to the limit)


def feasibility(m: Metrics, case: Case) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Exact limits check of a batch: ``(feasible (B,), utilization {kind: (B, N)})``."""
    util = {kind: getattr(m, f"max_{kind}") / case.limits.of(kind) for kind in KINDS}
    worst = np.maximum(np.maximum(util["velocity"], util["acceleration"]), util["jerk"])
    return worst.max(axis=-1) <= 1 + FEASIBILITY_RTOL, util


@dataclass(frozen=True, eq=False)
class Evaluation:
    """One timing of a case, evaluated exactly."""

    case: Case
    intervals: np.ndarray
    trajectory: Trajectory
    metrics: Metrics

    @property
    def feasible(self) -> bool:
        return bool(feasibility(self.metrics, self.case)[0])

    @property
    def mean_jerk_squared(self) -> float:
        """Sum over joints of the integral of jerk squared, divided by T (Eq. (1)'s measure)."""
        m = self.metrics
        return float(m.jerk_squared_integral.sum() / m.total_time)

    @property
    def utilization(self) -> dict[str, np.ndarray]:
        return feasibility(self.metrics, self.case)[1]

    def binding(self) -> tuple[str, int, float]:
        """The most-utilized limit: (kind, joint index from 0, max/limit)."""
        util = self.utilization
        kind = max(KINDS, key=lambda k: util[k].max())
        j = int(np.argmax(util[kind]))
        return kind, j, float(util[kind][j])

    def to_dict(self) -> dict:
        m = self.metrics
        return {
            "intervals": self.intervals.tolist(),
            "total_time": float(m.total_time),
            "max_velocity": m.max_velocity.tolist(),
            "max_acceleration": m.max_acceleration.tolist(),
            "max_jerk": m.max_jerk.tolist(),
            "jerk_squared_integral": m.jerk_squared_integral.tolist(),
            "mean_jerk_squared": self.mean_jerk_squared,
            "limits": self.case.limits.as_dict(),
            "feasible": self.feasible,
            "utilization": {k: v.tolist() for k, v in self.utilization.items()},
        }


def evaluate(case: Case, intervals) -> Evaluation:
    """Evaluate ``intervals`` (shape (n,), seconds) of ``case`` exactly."""
    interp = case.interpolator()
    h = np.asarray(intervals, dtype=float)
    traj = interp.trajectory(h)
    return Evaluation(case=case, intervals=h, trajectory=traj, metrics=traj.metrics())


CSV_CHUNK = 20_000  # rows per chunk: memory stays O(CSV_CHUNK × N) whatever the size


def sample_count(duration: float, rate: float, what: str = "rate") -> int:
    """Number of samples at ``rate`` Hz over ``duration`` s, both ends included; refused above
    ``jerklib.resources.MAX_SAMPLES`` with a message naming ``what``."""
    if not (np.isfinite(rate) and rate > 0):
        raise InputError(f"{what} must be a positive number of Hz, got {rate!r}")
    rows = np.floor(duration * rate + 1e-9) + 2
    if not np.isfinite(rows) or rows > resources.MAX_SAMPLES:
        raise InputError(
            f"{what} {rate:g} Hz over T = {duration:.4g} s gives {rows:.3g} samples; the cap is "
            f"{resources.MAX_SAMPLES:.0e} (jerklib.resources.MAX_SAMPLES): lower the {what}"
        )
    return int(rows)


def _chunk_times(duration: float, rate: float):
    """The sample times of ``Trajectory.sample(rate)``, in chunks of at most CSV_CHUNK."""
    count = int(np.floor(duration * rate + 1e-9))
    for start in range(0, count + 1, CSV_CHUNK):
        t = np.arange(start, min(start + CSV_CHUNK, count + 1)) / rate
        if start + CSV_CHUNK > count:  # the last chunk: end exactly at the duration
            if duration - t[-1] > 1e-9:
                t = np.append(t, duration)
            t[-1] = min(t[-1], duration)
        yield t


def write_trajectory_csv(fh, case: Case, traj: Trajectory, rate: float) -> int:
    """Write the trajectory sampled at ``rate`` Hz, both ends included, as CSV to ``fh``.

    Columns: t, q1..qN, dq1..dqN, ddq1..ddqN, dddq1..dddqN (deg, deg/s, deg/s², deg/s³), then
    x, y, z (tool position, mm) when the case has a robot. Written in chunks, so memory does
    not grow with the length; at most ``jerklib.resources.MAX_SAMPLES`` rows. Returns the
    number of rows.
    """
    sample_count(traj.duration, rate)
    N = traj.n_joints
    names = ["t"] + [f"{p}q{j + 1}" for p in ("", "d", "dd", "ddd") for j in range(N)]
    if case.robot is not None:
        names += ["x", "y", "z"]
    fh.write(",".join(names) + "\n")
    pp, rows = traj.ppoly, 0
    for t in _chunk_times(traj.duration, rate):
        d = [pp(t, nu=k) for k in range(4)]
        columns = [t[:, None], *d]
        if case.robot is not None:
            columns.append(tool_pose(case.robot, d[0])[:, :3, 3])
        np.savetxt(fh, np.hstack(columns), delimiter=",", fmt="%.10g")
        rows += t.size
    return rows


def trajectory_csv(case: Case, traj: Trajectory, rate: float) -> str:
    """``write_trajectory_csv`` into a string."""
    buf = io.StringIO()
    write_trajectory_csv(buf, case, traj, rate)
    return buf.getvalue()
