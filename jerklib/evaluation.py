"""Evaluating a timing exactly: maxima, jerk integrals, limits check, samples for output."""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from jerklib.case import Case
from jerklib.kinematics import tool_pose
from jerklib.limits import KINDS
from jerklib.spline import Metrics, Trajectory

__all__ = ["Evaluation", "evaluate", "feasibility", "trajectory_csv"]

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


def trajectory_csv(case: Case, traj: Trajectory, rate: float) -> str:
    """CSV text of the trajectory sampled at ``rate`` Hz, both ends included.

    Columns: t, q1..qN, dq1..dqN, ddq1..ddqN, dddq1..dddqN, then x, y, z (tool position, mm)
    when the case has a robot.
    """
    motion = traj.sample(rate)
    t, d = motion.t, motion.derivatives
    N = traj.n_joints
    names = ["t"] + [f"{p}q{j + 1}" for p in ("", "d", "dd", "ddd") for j in range(N)]
    columns = [t[:, None], *d]
    if case.robot is not None:
        names += ["x", "y", "z"]
        columns.append(tool_pose(case.robot, d[0])[:, :3, 3])
    buf = io.StringIO()
    np.savetxt(buf, np.hstack(columns), delimiter=",", header=",".join(names), comments="",
               fmt="%.10g")
    return buf.getvalue()
