"""Checking numeric input where it enters: one helper, one message style.

Every message names the field as the caller knows it (``[limits] jerk``, ``motion.t``) and the
first offending index, on one line.
"""

from __future__ import annotations

import numpy as np

from jerklib.errors import InputError

__all__ = ["finite_array"]


def finite_array(value, name: str, ndim: int | None = None, size: int | None = None,
                 positive: bool = False) -> np.ndarray:
    """A read-only float copy of ``value`` with finite entries.

    Parameters
    ----------
    value : array_like
        Numbers only: booleans and strings are rejected rather than converted.
    name : str
        The field, for messages.
    ndim : int, optional
        Required number of dimensions.
    size : int, optional
        Required length (of a 1-D array), with "one per joint" in the message.
    positive : bool
        Require every entry > 0.

    Raises
    ------
    InputError
        ``{name} must contain only numbers``, ``... must be a rectangular array``, ``... has
        shape ...``, ``{name} has k entries; expected n``, ``{name}[i, j] is not finite``,
        ``{name}[i] must be positive``.
    """
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        arr = value.astype(float)  # a numeric array: no per-element scan (a copy)
    else:
        try:
            flat = np.asarray(value, dtype=object).ravel()
        except ValueError:  # ragged nesting
            raise InputError(f"{name} must be a rectangular array of numbers") from None
        if value is None or any(isinstance(v, (bool, np.bool_, str, bytes, type(None)))
                                or (isinstance(v, np.ndarray) and v.dtype.kind == "b")
                                for v in flat):
            raise InputError(f"{name} must contain only numbers, got {value!r}"[:200])
        try:
            arr = np.array(value, dtype=float)  # a copy
        except OverflowError:
            raise InputError(f"{name} has a number too large for a float") from None
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a rectangular array of numbers") from None
    if ndim is not None and arr.ndim != ndim:
        raise InputError(f"{name} must be {ndim}-D, got shape {arr.shape}")
    if size is not None and arr.shape != (size,):
        raise InputError(f"{name} has {arr.size} entries; expected {size} (one per joint)")
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        idx = tuple(int(i) for i in bad[0])
        raise InputError(f"{name}{list(idx)} is not finite ({arr[idx]})".replace("[]", ""))
    if positive and np.any(arr <= 0):
        idx = tuple(int(i) for i in np.argwhere(arr <= 0)[0])
        raise InputError(f"{name}{list(idx)} must be positive, got {arr[idx]:g}")
    arr.setflags(write=False)
    return arr
