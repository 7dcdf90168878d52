"""Resource caps: the largest inputs jerklib accepts, and the memory check before big allocations.

Every large allocation is estimated first and refused, with one line naming the parameter,
when it would exceed a cap; nothing is allocated before the check. The caps are module
constants, read at call time, so a program that needs more may raise them first
(``jerklib.input_caps.MEMORY_CAP = 16 * GiB``).

Caps
----
MEMORY_CAP = 4 GiB
    The most memory one estimated allocation may need: an optimizer's state and history
    (runs x population x variables, runs x iterations), a batch of exact metrics, samples of a
    trajectory. ``check_memory(nbytes, what)`` raises ``InputError`` "X needs about N GiB; the
    cap is M GiB (jerklib.input_caps.MEMORY_CAP)".
MAX_POPULATION = 1,000,000
    Agents per run (``pop``, ``[optimizer] population``, ``bench --pop``).
MAX_RUNS = 10,000
    Runs advanced together (``seeds``, ``compare --runs``, ``bench --runs``).
MAX_ITERATIONS = 10,000,000
    Iterations per run (``iters``, ``[optimizer] iterations``, ``bench --iters``).
MAX_VIA_POINTS = 10,001
    Rows of ``via_points`` (n + 1, so at most 10,000 intervals).
MAX_SAMPLES = 10,000,000
    Rows of ``trajectory.csv`` (``--rate`` x T); the file is written in chunks, so this bounds
    the disk, not the memory (about 2.5 GB of CSV for 6 joints).
MAX_SEED = 2**63 - 1
    Integer seeds lie in [0, MAX_SEED], the range of a TOML integer.

Ranges
------
ANGLE_MAX = 1e6
    deg: the largest |value| of a via point (``jerklib.spline`` and ``jerklib.case``).
LIMIT_RANGE = [1e-9, 1e9]
    deg/s, deg/s², deg/s³ (and N·m): every limit of a case (``jerklib.case``; boundary values lie
    within them).
INTERVAL_RANGE = [1e-6, 1e20] s and INTERVAL_RATIO_MAX = 1e13
    Every interval the spline evaluates, and the largest ratio of the longest to the shortest
    interval of one timing (``jerklib.spline``).
INTERVAL_BOUNDS_RANGE = [1e-6, 1e6] s
    Both ``[objective] interval_bounds`` and every ``[path] reference_intervals`` entry
    (``jerklib.case``); its ratio of 1e12 keeps every timing an optimizer proposes (with room
    for finite-difference steps) within ``INTERVAL_RATIO_MAX``, and stretching a timing keeps
    the ratio.

Why these: with |angle| <= 1e6 deg and intervals of at least 1e-6 s, the largest intermediate
of the exact evaluation (the jerk integral, ~ 3600 dP^2 / h^5) stays below 1e47, far from
float overflow (1.8e308); intervals up to 1e20 s keep h^5 and the smallest matrix entries
(~ h^-4) in range; a ratio beyond ~1e15 makes the interior spline system singular in
floating point. The upper end is that large because a timing stretched until it meets limits
as small as 1e-9 (a factor of up to ~1e15) must still be evaluated.
"""

from jerklib.errors import InputError

__all__ = ["ANGLE_MAX", "GiB", "INTERVAL_BOUNDS_RANGE", "INTERVAL_RANGE", "INTERVAL_RATIO_MAX",
           "LIMIT_RANGE", "MAX_ITERATIONS", "MAX_POPULATION", "MAX_RUNS", "MAX_SAMPLES",
           "MAX_SEED", "MAX_VIA_POINTS", "MEMORY_CAP", "check_count", "check_memory",
           "optimizer_bytes"]

GiB = 1 << 30

MEMORY_CAP = 4 * GiB
MAX_POPULATION = 1_000_000
MAX_RUNS = 10_000
MAX_ITERATIONS = 10_000_000
MAX_VIA_POINTS = 10_001
MAX_SAMPLES = 10_000_000
MAX_SEED = 2**63 - 1

ANGLE_MAX = 1e6  # deg
LIMIT_RANGE = (1e-9, 1e9)  # deg/s, deg/s², deg/s³
INTERVAL_RANGE = (1e-6, 1e20)  # s
INTERVAL_RATIO_MAX = 1e13  # longest / shortest interval of one timing

INTERVAL_BOUNDS_RANGE = (1e-6, 1e6)  # s


def check_memory(nbytes: float, what: str) -> None:
    """Raise ``InputError`` if ``nbytes`` exceeds ``MEMORY_CAP``.

    Parameters
    ----------
    nbytes : float
        Estimated size of the allocation, bytes.
    what : str
        What would be allocated, naming the parameter that sets its size
        (``"population = 100000000 x 7 variables"``).

    Raises
    ------
    InputError
        ``{what} needs about {N} GiB; the cap is {M} GiB (jerklib.input_caps.MEMORY_CAP)``.
    """
    if nbytes > MEMORY_CAP:
        raise InputError(f"{what} needs about {nbytes / GiB:.3g} GiB; the cap is "
                         f"{MEMORY_CAP / GiB:g} GiB (jerklib.input_caps.MEMORY_CAP)")


def check_count(name: str, value: int, cap: str) -> int:
    """Raise ``InputError`` if the integer ``value`` of ``name`` exceeds the cap named ``cap``.

    ``cap`` is the name of one of this module's constants (``"MAX_RUNS"``); the message names
    both: ``runs = 100000000 exceeds the cap of 10000 (jerklib.input_caps.MAX_RUNS)``.
    """
    limit = globals()[cap]
    if value > limit:
        shown = str(value) if int(value).bit_length() <= 128 else \
            f"an integer of {int(value).bit_length()} bits"
        raise InputError(f"{name} = {shown} exceeds the cap of {limit} (jerklib.input_caps.{cap})")
    return value


def optimizer_bytes(runs: int, pop: int, dim: int, iters: int) -> int:
    """Estimated memory of ``runs`` optimizer runs advanced together, bytes.

    The (runs, pop, dim) state and its temporaries, plus the best-so-far history of
    ``iters`` iterations. The objective's own memory is not included (the caller knows it).
    """
    # The state: positions, fitness, velocities, personal bests, the asked points and the
    # update's temporaries, about 16 float64 arrays. The history: one (runs,) array per
    # iteration (8 bytes a run, ~120 bytes of array overhead), copied twice into the results.
    return runs * pop * dim * 16 * 8 + iters * (runs * 3 * 8 + 120)
