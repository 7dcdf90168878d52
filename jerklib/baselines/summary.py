"""What every baseline reports: one frozen summary type, the same fields for every method.

A baseline is a timing or a motion that jerklib compares its plan with: the spline family's
own exact optimum, minimum time and the paper's Table 10 intervals
(``jerklib.baselines.spline_family``), TOPP-RA and Ruckig (``jerklib.baselines.external``).
Units: seconds, degrees (maxima per joint in deg/s, deg/s², deg/s³; ``mean_jerk_squared`` is
Σⱼ∫qⱼ'''²dt / T in deg²/s⁶).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from jerklib.motion import Motion

__all__ = ["BaselineFailure", "BaselineSummary", "ParetoFront"]


def _floats(x) -> list[float]:
    return [float(v) for v in np.asarray(x, dtype=float).ravel()]


@dataclass(frozen=True, eq=False)
class BaselineSummary:
    """One baseline's figures.

    Attributes
    ----------
    method : str
        How it was computed, one line.
    total_time : float
        s.
    max_velocity, max_acceleration, max_jerk : ndarray, shape (N,)
        Per-joint maxima of |q'|, |q''|, |q'''|. Exact for the splines and Ruckig; from the
        sampled motion for TOPP-RA (see ``details["max_jerk_source"]``).
    mean_jerk_squared : float
        Σⱼ∫qⱼ'''²dt / T.
    feasible : bool
        Every limit held (exact check for the splines, sampled check with the stated
        tolerance for the external methods).
    wall_time_s : float
        Computation time, s.
    intervals : ndarray, shape (n,), or None
        The interval times, for baselines inside the spline family.
    objective : float or None
        Eq. (1) at ``intervals`` under the plan's weights, where it applies.
    details : mapping
        Method-specific JSON-ready figures (grid size, tolerance, notes, ...).
    motion : Motion or None
        The sampled motion, for the external baselines (not written to JSON).
    """

    method: str
    total_time: float
    max_velocity: np.ndarray
    max_acceleration: np.ndarray
    max_jerk: np.ndarray
    mean_jerk_squared: float
    feasible: bool
    wall_time_s: float
    intervals: np.ndarray | None = None
    objective: float | None = None
    details: Mapping = field(default_factory=dict)
    motion: Motion | None = field(default=None, repr=False)

    error = None  # a summary always has its figures; see BaselineFailure

    def to_dict(self) -> dict:
        """JSON-ready: the common fields, then ``details``."""
        out = {"total_time": float(self.total_time)}
        if self.intervals is not None:
            out["intervals"] = _floats(self.intervals)
        out.update({
            "max_velocity": _floats(self.max_velocity),
            "max_acceleration": _floats(self.max_acceleration),
            "max_jerk": _floats(self.max_jerk),
            "mean_jerk_squared": float(self.mean_jerk_squared),
            "feasible": bool(self.feasible),
            "wall_time_s": float(self.wall_time_s),
        })
        if self.objective is not None:
            out["objective"] = float(self.objective)
        out["method"] = self.method
        out.update(self.details)
        return out


@dataclass(frozen=True)
class BaselineFailure:
    """A baseline whose solver failed: what was tried and the one-line reason."""

    method: str
    error: str

    def to_dict(self) -> dict:
        return {"method": self.method, "error": self.error}


@dataclass(frozen=True, eq=False)
class ParetoFront:
    """The time-jerk Pareto front: minimum Σⱼ∫qⱼ'''²dt/T at each total time, every limit held.

    Attributes
    ----------
    total_time : ndarray, shape (P,)
        s, increasing.
    mean_jerk_squared : ndarray, shape (P,)
        deg²/s⁶.
    intervals : ndarray, shape (P, n)
        s.
    wall_time_s : float
    """

    total_time: np.ndarray
    mean_jerk_squared: np.ndarray
    intervals: np.ndarray
    wall_time_s: float

    def at(self, T: float) -> float:
        """Linear interpolation of the front at total time ``T`` (NaN outside its range)."""
        t, j = self.total_time, self.mean_jerk_squared
        if not t[0] <= T <= t[-1]:
            return float("nan")
        return float(np.interp(T, t, j))

    def to_dict(self) -> dict:
        return {"total_time": _floats(self.total_time),
                "mean_jerk_squared": _floats(self.mean_jerk_squared),
                "intervals": np.asarray(self.intervals, dtype=float).tolist(),
                "wall_time_s": float(self.wall_time_s)}
