"""Joint limits: the kinds, their units, and one validated per-joint limit set.

Units are degrees and seconds; every limit is symmetric (|q'| <= velocity and so on). The
spelling of the units here is the one used in every message, table and figure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jerklib.errors import InputError
from jerklib.validation import finite_array

__all__ = ["KINDS", "LABELS", "ORDER", "UNITS", "Limits", "as_vector"]

KINDS = ("velocity", "acceleration", "jerk")
"""The limited quantities, in derivative order."""
ORDER = {"velocity": 1, "acceleration": 2, "jerk": 3}
"""Time derivative of q each kind limits."""
UNITS = {"position": "deg", "velocity": "deg/s", "acceleration": "deg/s²", "jerk": "deg/s³"}
LABELS = {"position": "angle", "velocity": "velocity", "acceleration": "acceleration",
          "jerk": "jerk"}


def as_vector(value, name: str, n: int | None = None, positive: bool = False) -> np.ndarray:
    """A read-only float vector of shape (n,), finite (and > 0 if ``positive``)."""
    return finite_array(value, name, ndim=1, size=n, positive=positive)


@dataclass(frozen=True, eq=False)
class Limits:
    """Per-joint symmetric limits: |q'| <= velocity, |q''| <= acceleration, |q'''| <= jerk.

    Parameters
    ----------
    velocity, acceleration, jerk : array_like, shape (N,)
        Positive finite numbers, deg/s, deg/s², deg/s³. Stored as read-only float arrays.

    Raises
    ------
    InputError
        ``[limits] <kind>`` named, for non-finite, non-positive or mismatched entries.
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def __post_init__(self):
        n = None
        for kind in KINDS:
            arr = as_vector(getattr(self, kind), f"[limits] {kind}", n, positive=True)
            n = arr.size
            object.__setattr__(self, kind, arr)

    @property
    def n_joints(self) -> int:
        return self.velocity.size

    def of(self, kind: str) -> np.ndarray:
        """The limits of ``kind`` ("velocity", "acceleration" or "jerk"), shape (N,)."""
        if kind not in KINDS:
            raise InputError(f"limit kind must be one of {', '.join(KINDS)}, got {kind!r}")
        return getattr(self, kind)

    def stacked(self) -> np.ndarray:
        """Shape (3, N): velocity, acceleration and jerk rows."""
        return np.stack([self.velocity, self.acceleration, self.jerk])

    def as_dict(self) -> dict[str, list[float]]:
        return {k: getattr(self, k).tolist() for k in KINDS}
