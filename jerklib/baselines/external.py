"""External time-optimal baselines: TOPP-RA (toppra) and Ruckig (community edition).

Both answer "how fast could the case's motion be without the paper's optimizer?", and both
miss part of the paper's problem, which is why they are baselines and not competitors:

* ``toppra_baseline`` — TOPP-RA (Pham & Pham, "A New Approach to Time-Optimal Path
  Parameterization Based on Reachability Analysis", IEEE T-RO 2018; package ``toppra`` 0.6.10)
  retimes the *geometric path* of the case's spline under the velocity and acceleration limits.
  It has no jerk constraint: its output has piecewise-constant path acceleration over the grid,
  so the joint acceleration jumps at grid points and the jerk is unbounded (Dirac impulses).
* ``ruckig_baseline`` — Ruckig (Berscheid & Kröger, "Jerk-limited Real-time Trajectory
  Generation with Arbitrary Target States", RSS 2021; package ``ruckig`` 0.19.4, community
  edition) moves from via point to via point with a full stop (zero velocity and acceleration)
  at each, time-optimal under velocity, acceleration and jerk limits, all joints synchronized
  per segment. Passing intermediate waypoints without stopping needs Ruckig Pro.

Units: degrees and seconds throughout (limits in °/s, °/s², °/s³). toppra and ruckig are
imported inside the functions, so importing jerklib never imports them (toppra's
``algorithm`` module imports matplotlib at import time).

Choices made here (the paper gives neither baseline; paper-notes Section IV.B quotes ≈ 9.9 s and
15.84 s):

* TOPP-RA path: the exact piecewise-quintic spline of the case at ``intervals`` (in
  ``run_baselines`` the plan's own timing, i.e. the path the plan executes, and, labelled
  ``toppra_unoptimized_path``, the reference 6 s intervals), wrapped as a toppra geometric path
  with no re-interpolation. Its parameter is the normalized joint-space arc length
  (``_ArcLengthPath``), a regular one: |dq/dσ| is the path's length everywhere. (By the
  spline's own time, dq/dt vanishes at the rest ends, toppra enforces the limits only at grid
  points, and a uniform grid overshot the acceleration limit by about 2 % in the last
  milliseconds; a tuned end refinement, ``default_grid``, is kept for ``parameter="time"``.)
  Solver wrapper ``seidel``; output parametrizer ``ParametrizeConstAccel`` (the algorithm's
  own discrete solution: constant path acceleration per grid cell). toppra's default
  ``ParametrizeSpline`` refits a cubic spline through the grid points, which overshoots the
  acceleration limits by 15–20 % on this case, so it is not used.
* TOPP-RA grid: ``ARC_LENGTH_GRID_POINTS`` = 2001 uniform points in σ. The duration converges
  like 1/G (``benchmarks/bench_toppra_grid.py``: the paper's 30 s path gives 9.8711, 9.8637,
  9.8592, 9.8579, 9.8576 s at 1001, 2001, 5001, 10001, 20001 points; the optimized path
  8.5970, 8.5918, 8.5886, 8.5876, 8.5874 s), so 2001 points are within 0.1 % of the converged
  duration, and the limits hold to 0.1 % (``tolerance``) on a 10 kHz check.
* TOPP-RA jerk: reported three ways, all labelled — (a) the exact jerk of the smooth part
  inside grid cells, q'''ṡ³ + 3q''ṡs̈; (b) the jumps of joint acceleration at grid points,
  q'(s_i)(s̈_i − s̈_{i−1}), which make the true jerk unbounded; (c) finite differences of the
  acceleration sampled at ``jerk_step`` (default 1.5 ms), whose maximum and ∫jerk² grow like
  1/step because of (b). The returned ``dddq`` is (c) at the output sampling step.
* Ruckig: jerk is piecewise constant, read exactly from the per-joint phase profiles
  (``Trajectory.profiles``); ∫jerk² is the exact sum of duration × jerk² over the phases.
* Feasibility: checked on the dense output sample, relative tolerance ``tolerance`` on each
  limit (TOPP-RA default 0.1 %, because of its grid discretization; Ruckig default 1e-6).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from jerklib.baselines.summary import BaselineSummary, mean_over
from jerklib.errors import BaselineError, InputError
from jerklib.motion import Motion
from jerklib.spline import Trajectory, interpolate

__all__ = ["ruckig_baseline", "ruckig_optimized_states", "ruckig_scaled_states",
           "ruckig_via_states", "toppra_baseline", "via_point_states"]

DEFAULT_RATE = 1000.0  # Hz, output sampling
DEFAULT_GRID_POINTS = 1001  # TOPP-RA grid points by time (plus end refinement)
ARC_LENGTH_GRID_POINTS = 2001
"""Uniform TOPP-RA grid points by arc length: on the paper's case within 0.06 % of the
duration at 20,001 points, and within 0.01 % of the acceleration limits on a 10 kHz check
(``benchmarks/bench_toppra_grid.py``, ``docs/performance.md``)."""
PATH_PARAMETERS = ("arc_length", "time")
MAX_GRID_REFINEMENTS = 16
"""With the default arc-length grid, the cells inside which the retiming exceeds a velocity
or acceleration limit by more than ``tolerance`` (checked at ``CELL_CHECKS`` points per cell,
then on the output at ``rate``) are halved with their neighbours, and toppra runs again, up to
this many times. The limits hold only at grid points, and the path's curvature in σ can grow
without bound: at a rest end (the paper's 30 s path exceeds the acceleration limit by 0.13 %
in its last cell on the uniform grid) and where the joint-space speed is low and the path
turns (a random 101-via-point path: 40 % over on 2001 points, 0.1 % after 9 refinements)."""

END_REFINEMENT = (20, 1e-3, 1 / 30)  # points per end; nearest, farthest distance (x path length)
DEFAULT_JERK_STEP = 1.5e-3  # s, finite-difference step for TOPP-RA's jerk (paper-notes IV.B)


def _import_toppra():
    """toppra, without importing matplotlib (toppra imports ``matplotlib.pyplot`` at module
    level, only to plot; 0.3-0.5 s, of which the ``matplotlib`` package itself about 0.1 s):
    while toppra loads, ``matplotlib`` and ``matplotlib.pyplot`` are stand-ins that import the
    real modules on first attribute use, and they leave ``sys.modules`` afterwards (only those
    not already imported are stood in for; with pyplot imported, toppra simply loads)."""
    import sys
    import types

    if "toppra.algorithm" not in sys.modules and "matplotlib.pyplot" not in sys.modules:
        class _Deferred(types.ModuleType):
            def __getattr__(self, name):
                import importlib

                return getattr(importlib.import_module(self.__name__), name)

        stand_ins = {"matplotlib.pyplot": _Deferred("matplotlib.pyplot")}
        if "matplotlib" not in sys.modules:
            package = stand_ins["matplotlib"] = _Deferred("matplotlib")
            package.__path__ = []  # a package, so that ``import matplotlib.pyplot`` finds pyplot
            package.pyplot = stand_ins["matplotlib.pyplot"]
        sys.modules.update(stand_ins)
        try:
            import toppra.algorithm  # noqa: F401
        finally:
            for name in stand_ins:
                del sys.modules[name]
    import toppra
    import toppra.algorithm
    import toppra.constraint

    return toppra


def _sample_times(duration: float, rate: float, extra=()) -> np.ndarray:
    if not (np.isfinite(rate) and rate > 0):
        raise InputError(f"rate must be a positive number of Hz, got {rate!r}")
    count = int(np.floor(duration * rate + 1e-9))
    t = np.concatenate([np.arange(count + 1) / rate, [duration], np.asarray(extra, float)])
    return np.unique(np.clip(t, 0.0, duration))


def _limit_check(limits, dq, ddq, dddq, tolerance: float) -> dict:
    """Max utilization per kind (max over samples and joints of |x| / limit) and pass flags."""
    out = {}
    for name, x in (("velocity", dq), ("acceleration", ddq), ("jerk", dddq)):
        util = float(np.max(np.abs(x) / getattr(limits, name)))
        out[f"max_{name}_utilization"] = util
        out[f"{name}_within_limits"] = bool(util <= 1 + tolerance)
    return out


# --- TOPP-RA -------------------------------------------------------------------------------


class _ExactPath:
    """Our piecewise quintic as a toppra geometric path (duck-typed AbstractGeometricPath).

    The path parameter s is the spline's own time, s in [0, T]; ``path(s, order)`` returns
    shape (N,) for scalar s and (M, N) for s of shape (M,).
    """

    def __init__(self, trajectory: Trajectory):
        pp = trajectory.ppoly
        self._pp = [pp] + [pp.derivative(k) for k in range(1, 4)]
        self._end = trajectory.duration
        self._dof = trajectory.n_joints

    def __call__(self, s, order: int = 0):
        scalar = np.ndim(s) == 0
        out = self._pp[order](np.clip(np.atleast_1d(np.asarray(s, float)), 0.0, self._end))
        return out[0] if scalar else out

    @property
    def dof(self) -> int:
        return self._dof

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, self._end])

    @property
    def waypoints(self):
        return None


class _ArcLengthPath(_ExactPath):
    """The spline's geometric path by its normalized joint-space arc length σ in [0, 1]
    (duck-typed toppra AbstractGeometricPath): a regular parameter, |dq/dσ| = L (the path's
    length, °) everywhere, where the spline's own time has dq/dt -> 0 at rest ends (which made
    toppra overshoot there on a uniform grid).

    σ(t) = (1/L) ∫_0^t |q'(τ)| dτ is tabulated per cell (``cells`` per segment, Gauss-Legendre
    with ``GAUSS_NODES`` nodes) and inverted by safeguarded Newton steps to ``t`` within 1e-13
    of the duration. Derivatives by σ from those by t, with u = q'/|q'|, r = |q'|:
    q_σ = L u, q_σσ = L² w / r² with w = q'' - (u·q'') u, q_σσσ = L³ (w' / r³ - 2 (u·q'') w /
    r⁴), w' = q''' - (u'·q'' + u·q''') u - (u·q'') u', u' = w / r. Next to a rest end q_σσ
    grows without bound (like σ^(-2/3) when q' and q'' vanish there); at the rest end itself,
    where TOPP-RA multiplies it by σ̇² = 0, q_σσ and q_σσσ are returned as 0 (their values a
    relative 1e-9 inside, about 1e17, made toppra's solver fail), and q_σ as L u a relative
    1e-9 inside.
    """

    GAUSS_NODES = 8

    def __init__(self, trajectory: Trajectory, cells: int = 64):
        super().__init__(trajectory)
        self._T = trajectory.duration
        edges = np.unique(np.concatenate([np.linspace(a, b, cells + 1) for a, b in
                                          zip(trajectory.breaks[:-1], trajectory.breaks[1:],
                                              strict=True)]))
        self._t = edges
        self._x, self._w = np.polynomial.legendre.leggauss(self.GAUSS_NODES)
        lengths = self._integral(edges[:-1], edges[1:])
        self._s = np.concatenate([[0.0], np.cumsum(lengths)])
        self._r = self._speed(edges)
        self.length = float(self._s[-1])
        self._last = None
        if not self.length > 0:
            raise BaselineError("the path has zero length: every via point is the same")

    def _speed(self, t):
        return np.linalg.norm(self._pp[1](t), axis=-1)

    def _integral(self, a, b):
        """∫_a^b |q'| dt for arrays a, b (same shape)."""
        mid, half = (a + b) / 2, (b - a) / 2
        t = mid[..., None] + half[..., None] * self._x
        return half * (self._speed(t.ravel()).reshape(t.shape) @ self._w)

    def time_at(self, sigma) -> np.ndarray:
        """The spline time t (s) at which the normalized arc length is ``sigma``, shape as σ."""
        s = np.clip(np.asarray(sigma, dtype=float), 0.0, 1.0) * self.length
        k = np.clip(np.searchsorted(self._s, s, side="right") - 1, 0, self._t.size - 2)
        lo, hi = self._t[k].copy(), self._t[k + 1].copy()
        base = self._s[k]
        span = self._s[k + 1] - base
        x = np.where(span > 0, (s - base) / np.where(span > 0, span, 1.0), 0.0)
        # start: cubic Hermite of t(s) with slopes 1 / |q'| (linear in a cell at a rest end)
        m0, m1 = self._r[k] * (hi - lo), self._r[k + 1] * (hi - lo)
        hermite = (m0 > 0) & (m1 > 0)
        d0 = np.where(hermite, span / np.where(hermite, m0, 1.0), 1.0)
        d1 = np.where(hermite, span / np.where(hermite, m1, 1.0), 1.0)
        x = x + x * (1 - x) * ((1 - x) * (d0 - 1) - x * (d1 - 1)) * hermite
        t = lo + np.clip(x, 0.0, 1.0) * (hi - lo)
        todo = np.arange(t.size)
        for _ in range(100):  # Newton converges linearly only next to a rest end
            kk, tt = k[todo], t[todo]
            f = base[todo] + self._integral(self._t[kk], tt) - s[todo]
            lo[todo] = np.where(f < 0, tt, lo[todo])
            hi[todo] = np.where(f < 0, hi[todo], tt)
            r = self._speed(tt)
            new = tt - np.where(r > 0, f / np.where(r > 0, r, 1.0), np.inf)
            bad = ~((new >= lo[todo]) & (new <= hi[todo]))  # NaN / inf too
            new = np.where(bad, (lo[todo] + hi[todo]) / 2, new)
            t[todo] = new
            todo = todo[np.abs(new - tt) > 1e-13 * self._T]
            if not todo.size:
                break
        return t

    def __call__(self, sigma, order: int = 0):
        scalar = np.ndim(sigma) == 0
        sigma = np.atleast_1d(np.asarray(sigma, dtype=float))
        if self._last is not None and np.array_equal(sigma, self._last[0]):
            t = self._last[1]  # toppra and the output ask for several orders at the same σ
        else:
            t = self.time_at(sigma)
            self._last = (sigma.copy(), t)
        if order == 0:
            out = self._pp[0](t)
        else:
            eps = 1e-9 * self._T
            rest = self._r[[0, -1]] <= 1e-12 * self._r.max()  # q' = 0 at the start, the end
            at_rest = ((t < eps) & rest[0]) | ((t > self._T - eps) & rest[1])
            t = np.clip(t, eps, self._T - eps)
            d1, d2, d3 = (self._pp[k](t) for k in (1, 2, 3))
            r = np.linalg.norm(d1, axis=-1, keepdims=True)
            u = d1 / r
            L = self.length
            if order == 1:
                out = L * u
            else:
                uq2 = np.sum(u * d2, axis=-1, keepdims=True)
                w = d2 - uq2 * u
                if order == 2:
                    out = L**2 * w / r**2
                else:
                    du = w / r
                    dw = d3 - (np.sum(du * d2, axis=-1, keepdims=True)
                               + np.sum(u * d3, axis=-1, keepdims=True)) * u - uq2 * du
                    out = L**3 * (dw / r**3 - 2 * uq2 * w / r**4)
                out = np.where(at_rest[:, None], 0.0, out)
        return out[0] if scalar else out

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, 1.0])


def default_grid(path_end: float, points: int = DEFAULT_GRID_POINTS) -> np.ndarray:
    """Uniform grid over [0, ``path_end``] with geometric refinement at both rest ends.

    Returns
    -------
    ndarray, shape (G,)
        Strictly increasing path positions (s); see the module docstring for why.
    """
    if int(points) != points or points < 2:
        raise InputError(f"grid_points must be an integer >= 2, got {points!r}")
    grid = np.linspace(0.0, path_end, int(points))
    count, near, far = END_REFINEMENT
    ends = np.geomspace(near * path_end, far * path_end, count)
    return np.unique(np.concatenate([grid, ends, path_end - ends]))


def _const_accel_profile(gridpoints, sd):
    """Grid times, path velocities and per-cell path accelerations of the const-accel output.

    Same formulas as ``toppra.parametrizer.ParametrizeConstAccel`` (vectorized).

    Returns
    -------
    t_grid : ndarray, shape (G,)
    sd : ndarray, shape (G,)
    sdd : ndarray, shape (G - 1,)
    """
    ds = np.diff(gridpoints)
    sdd = 0.5 * np.diff(sd**2) / ds
    t_grid = np.concatenate([[0.0], np.cumsum(2 * ds / (sd[:-1] + sd[1:]))])
    return t_grid, sd, sdd


def _evaluate_const_accel(path, gridpoints, t_grid, sd, sdd, t):
    """Joint q, q', q'' and the smooth-part q''' of the retimed path at times t.

    Returns
    -------
    ndarray, shape (4, M, N)
    """
    i = np.clip(np.searchsorted(t_grid, t, side="right") - 1, 0, len(sdd) - 1)
    tau = t - t_grid[i]
    u = sdd[i]
    v = sd[i] + u * tau
    s = gridpoints[i] + sd[i] * tau + 0.5 * u * tau**2
    d1, d2, d3 = path(s, 1), path(s, 2), path(s, 3)
    v_, u_ = v[:, None], u[:, None]
    return np.stack([
        path(s, 0),
        d1 * v_,
        d2 * v_**2 + d1 * u_,
        d3 * v_**3 + 3 * d2 * v_ * u_,
    ])


def _stops_inside(trajectory: Trajectory, cells: int = 64) -> bool:
    """Whether the joint-space velocity vanishes inside the path (every joint at rest at
    once), seen on ``cells`` points per segment: one joint that reverses, or a speed below
    1e-9 of the largest."""
    t = np.unique(np.concatenate([np.linspace(a, b, cells + 1) for a, b in
                                  zip(trajectory.breaks[:-1], trajectory.breaks[1:],
                                      strict=True)]))[1:-1]
    if not t.size:
        return False
    v = trajectory.ppoly.derivative(1)(t)  # (M, N)
    speed = np.linalg.norm(v, axis=1)
    if np.any(speed <= 1e-9 * speed.max()):
        return True
    return v.shape[1] == 1 and bool(np.any(np.diff(np.sign(v[:, 0])) != 0))


CELL_CHECKS = 8
"""Points inside each grid cell at which the grid refinement checks the limits."""


def _cells_over(path, limits, grid, sd, sdd, tolerance: float) -> np.ndarray:
    """Grid cells inside which the const-accel retiming exceeds a velocity or acceleration
    limit by more than ``tolerance``, checked at ``CELL_CHECKS`` points per cell: indices."""
    frac = (np.arange(CELL_CHECKS) + 0.5) / CELL_CHECKS
    ds = np.diff(grid)
    s = (grid[:-1, None] + ds[:, None] * frac).ravel()
    x = np.maximum((sd[:-1, None] ** 2 + 2 * sdd[:, None] * ds[:, None] * frac).ravel(), 0.0)
    u = np.repeat(sdd, CELL_CHECKS)
    d1, d2 = path(s, 1), path(s, 2)
    util = np.maximum(np.max(np.abs(d1 * np.sqrt(x)[:, None]) / limits.velocity, axis=1),
                      np.max(np.abs(d1 * u[:, None] + d2 * x[:, None]) / limits.acceleration,
                             axis=1))
    return np.unique(np.flatnonzero(util > 1 + tolerance) // CELL_CHECKS)


def toppra_baseline(
    case,
    intervals=None,
    grid_points=None,
    rate: float = DEFAULT_RATE,
    jerk_step: float = DEFAULT_JERK_STEP,
    tolerance: float = 1e-3,
    parameter: str = "arc_length",
    check_rate: float | None = None,
) -> BaselineSummary:
    """Time-optimal retiming of the case's spline path by TOPP-RA (no jerk constraint).

    Parameters
    ----------
    case : jerklib.case.Case
        Via points (°) and Table-9-style limits; only velocity and acceleration constrain
        TOPP-RA, jerk is only checked.
    intervals : array_like, shape (n,), optional
        Timing of the spline whose geometric path is retimed (s); default
        ``case.reference_intervals``.
    grid_points : int or array_like, shape (G,), optional
        An int: that many uniform points (with ``parameter="time"`` plus the end refinement of
        ``default_grid``); an array: the path positions themselves (from 0 to the parameter's
        end, increasing). Default ``ARC_LENGTH_GRID_POINTS`` (2001, halved where the output
        exceeds a limit by more than ``tolerance``: ``MAX_GRID_REFINEMENTS``) or, by time, 1001.
    rate : float
        Output sampling rate, Hz (default 1000).
    jerk_step : float
        Step of the finite-difference jerk in the summary, s (default 1.5 ms).
    tolerance : float
        Relative tolerance of the limit checks (default 0.1 %).
    check_rate : float, optional
        Sampling rate (Hz) of the output check that drives the grid refinement; default
        ``rate``.
    parameter : {"arc_length", "time"}
        The path parameter toppra sees: the normalized joint-space arc length (default; a
        regular parameter, see ``_ArcLengthPath``) or the spline's own time (the earlier
        choice, which needs the tuned end refinement of ``default_grid``).

    Returns
    -------
    BaselineSummary
        ``total_time`` (s), ``max_jerk`` (the finite-difference jerk), ``mean_jerk_squared``
        (from it; grows like 1/step), ``motion``; ``details``: ``grid_size``, ``max_velocity`` /
        ``max_acceleration`` (per joint, °/s, °/s²), ``max_*_utilization`` and
        ``*_within_limits`` (velocity, acceleration; jerk uses the finite-difference jerk),
        ``feasible`` (all three), ``max_jerk_smooth`` (per joint, exact inside grid cells),
        ``max_acceleration_jump`` (per joint, °/s², at grid points), ``max_jerk_fd`` (per
        joint, at ``jerk_fd_step``), ``jerk_squared_integral_over_T_sampled`` (sum over joints
        of ∫jerk²/T from that finite-difference jerk; grows like 1/step),
        ``jerk_squared_integral_over_T_smooth`` (smooth part only, trapezoid on the output
        sample), ``wall_time`` (s, toppra setup and solve). ``dddq`` is the
        finite-difference jerk at the output step (np.gradient of ``ddq``).

    Raises
    ------
    BaselineError
        If toppra fails to parametrize the path (``compute_trajectory`` returned None).
    """
    toppra = _import_toppra()

    if intervals is None:
        if case.reference_intervals is None:
            raise InputError("case has no reference_intervals; pass intervals")
        intervals = case.reference_intervals
    if parameter not in PATH_PARAMETERS:
        raise InputError(f"parameter must be one of {', '.join(PATH_PARAMETERS)}, got "
                         f"{parameter!r}")
    trajectory = interpolate(case.via_points, intervals, **case.boundary)
    stops = parameter == "arc_length" and _stops_inside(trajectory)
    if stops:  # arc length is not a parameter through a stop (the direction flips there)
        parameter = "time"
    if parameter == "arc_length":
        path = _ArcLengthPath(trajectory)
        end = 1.0
        points = ARC_LENGTH_GRID_POINTS if grid_points is None else grid_points
    else:
        path = _ExactPath(trajectory)
        end = trajectory.duration
        points = DEFAULT_GRID_POINTS if grid_points is None else grid_points
    if np.ndim(points) == 0:
        if parameter == "arc_length":
            if isinstance(points, bool) or int(points) != points or points < 2:
                raise InputError(f"grid_points must be an integer >= 2, got {points!r}")
            grid = np.linspace(0.0, 1.0, int(points))
        else:
            grid = default_grid(end, points)
    else:
        grid = np.asarray(points, dtype=float)
        if grid.ndim != 1 or grid.size < 2 or not np.all(np.diff(grid) > 0):
            raise InputError("grid_points must be an int or an increasing 1-D array")
        if abs(grid[0]) > 1e-12 or abs(grid[-1] - end) > 1e-9 * max(end, 1):
            raise InputError(f"grid_points must run from 0 to the path parameter's end {end:g}")
        grid = grid.copy()
        grid[0], grid[-1] = 0.0, end
    if check_rate is not None and not (isinstance(check_rate, int | float)
                                       and np.isfinite(check_rate) and check_rate > 0):
        raise InputError(f"check_rate must be a positive number of Hz, got {check_rate!r}")
    if not (np.isfinite(jerk_step) and jerk_step > 0):
        raise InputError(f"jerk_step must be a positive number of seconds, got {jerk_step!r}")

    start = time.perf_counter()
    constraints = [
        toppra.constraint.JointVelocityConstraint(case.limits.velocity),
        toppra.constraint.JointAccelerationConstraint(case.limits.acceleration),
    ]
    refinements, refine = 0, grid_points is None and parameter == "arc_length"
    while True:
        algorithm = toppra.algorithm.TOPPRA(
            constraints,
            path,
            gridpoints=grid,
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )
        output = algorithm.compute_trajectory(0.0, 0.0)
        if output is None:
            raise BaselineError(
                f"toppra could not parametrize the path ({len(grid)} grid points): return "
                f"code {algorithm.problem_data.return_code}"
            )
        sd = np.asarray(algorithm.problem_data.sd_vec, dtype=float).ravel()
        t_grid, sd, sdd = _const_accel_profile(grid, sd)
        duration = float(output.duration)
        if abs(t_grid[-1] - duration) > 1e-9 * duration:
            raise BaselineError("internal: the const-accel profile disagrees with toppra's "
                                "output")
        more = refine and refinements < MAX_GRID_REFINEMENTS
        cells = _cells_over(path, case.limits, grid, sd, sdd, tolerance) if more else []
        if not len(cells):  # on samples at check_rate
            t = _sample_times(duration, check_rate or rate)
            q, dq, ddq, jerk_smooth = _evaluate_const_accel(path, grid, t_grid, sd, sdd, t)
            over = np.maximum(np.max(np.abs(dq) / case.limits.velocity, axis=1),
                              np.max(np.abs(ddq) / case.limits.acceleration, axis=1))
            if more:
                cells = np.unique(np.searchsorted(t_grid, t[over > 1 + tolerance],
                                                  side="right") - 1)
            if not len(cells):
                break
        # the limits hold only at grid points: halve the cells where the motion inside exceeds
        # one, and the cell on each side of them
        refinements += 1
        cells = np.unique(np.clip(np.asarray(cells)[:, None] + np.arange(-1, 2), 0,
                                  grid.size - 2))
        grid = np.unique(np.concatenate([grid, (grid[cells] + grid[cells + 1]) / 2]))
    wall = time.perf_counter() - start
    if check_rate is not None and check_rate != rate:
        t = _sample_times(duration, rate)
        q, dq, ddq, jerk_smooth = _evaluate_const_accel(path, grid, t_grid, sd, sdd, t)
    dddq = np.gradient(ddq, t, axis=0)

    # Finite-difference jerk at jerk_step: forward differences of accelerations on a uniform grid.
    t_fd = np.linspace(0.0, duration, max(int(np.ceil(duration / jerk_step)), 1) + 1)
    step = t_fd[1] - t_fd[0]
    acc_fd = _evaluate_const_accel(path, grid, t_grid, sd, sdd, t_fd)[2]
    jerk_fd = np.diff(acc_fd, axis=0) / step
    jumps = path(grid[1:-1], 1) * np.diff(sdd)[:, None]  # (G - 2, N)

    checks = _limit_check(case.limits, dq, ddq, dddq, tolerance)
    jerk_fd_util = float(np.max(np.abs(jerk_fd) / case.limits.jerk))
    checks["max_jerk_utilization"] = jerk_fd_util
    checks["jerk_within_limits"] = bool(jerk_fd_util <= 1 + tolerance)
    details = {
        "path": "exact quintic spline at intervals " + str([float(h) for h in intervals]),
        "path_parameter": parameter,
        **({"path_parameter_note": "the joint-space velocity vanishes inside the path, where "
            "arc length is no parameter: TOPP-RA sees the spline's own time"} if stops else {}),
        "intervals": [float(h) for h in intervals],
        "spline_duration": trajectory.duration,
        "grid_size": int(len(grid)),
        "grid_refinements": refinements,
        **checks,
        "tolerance": tolerance,
        "jerk_note": "acceleration jumps at grid points: true jerk unbounded; "
        "max_jerk and mean_jerk_squared grow like 1/jerk_fd_step",
        "max_jerk_source": "max_jerk_fd",
        "max_jerk_smooth": np.max(np.abs(jerk_smooth), axis=0).tolist(),
        "max_acceleration_jump": np.max(np.abs(jumps), axis=0).tolist()
        if jumps.size
        else [0.0] * case.n_joints,
        "jerk_fd_step": step,
        "jerk_squared_integral_over_T_smooth": mean_over(
            float(np.sum(np.trapezoid(jerk_smooth**2, t, axis=0))), duration),
        "sample_rate": rate,
    }
    return BaselineSummary(
        method="TOPP-RA (toppra 0.6.10, seidel, ParametrizeConstAccel, "
               + ("by arc length)" if parameter == "arc_length" else "by the spline's time)"),
        total_time=duration,
        max_velocity=np.max(np.abs(dq), axis=0),
        max_acceleration=np.max(np.abs(ddq), axis=0),
        max_jerk=np.max(np.abs(jerk_fd), axis=0),
        mean_jerk_squared=mean_over(float(np.sum(jerk_fd**2) * step), duration),
        feasible=bool(checks["velocity_within_limits"] and checks["acceleration_within_limits"]
                      and checks["jerk_within_limits"]),
        wall_time_s=wall,
        details=details,
        motion=Motion(t, q, dq, ddq, dddq),
    )


# --- Ruckig --------------------------------------------------------------------------------


def ruckig_baseline(case, rate: float = DEFAULT_RATE, tolerance: float = 1e-6) -> BaselineSummary:
    """Jerk-limited time-optimal stop-and-go motion through the via points (Ruckig).

    Each segment P_i -> P_{i+1} starts and ends at rest (zero velocity and acceleration) and is
    computed offline by Ruckig under the case's velocity, acceleration and jerk limits, with
    Ruckig's default time synchronization (all joints finish the segment together). Passing
    the intermediate via points with nonzero states is ``ruckig_via_states``.

    Parameters
    ----------
    case : jerklib.case.Case
        Via points, shape (n + 1, N), °; limits °/s, °/s², °/s³.
    rate : float
        Output sampling rate, Hz (default 1000); the segment boundaries are always sampled.
    tolerance : float
        Relative tolerance of the limit checks (default 1e-6).

    Returns
    -------
    BaselineSummary
        ``total_time`` (s), exact maxima and ``mean_jerk_squared``, ``motion``; ``details``:
        ``segment_durations`` (n, s), ``segment_starts``,
        ``max_velocity`` / ``max_acceleration`` / ``max_jerk`` (per joint, exact from the
        phase profiles), ``max_*_utilization`` and ``*_within_limits`` on the sample,
        ``feasible``, ``jerk_squared_integral_over_T`` (sum over joints of ∫jerk² / T,
        exact), ``wall_time`` (s, Ruckig calculation of all segments). The samples are evaluated
        exactly from the phase profiles (they agree with ``Trajectory.at_time``); ``dddq`` is
        the piecewise-constant jerk (right-continuous).

    Raises
    ------
    BaselineError
        If Ruckig reports an error for a segment.
    """
    N = case.n_joints
    zeros = np.zeros((case.n_intervals + 1, N))
    return _ruckig_through(case, zeros, zeros, rate, tolerance,
                           "Ruckig 0.19.4 community, stop at every via point, time "
                           "synchronization")


def via_point_states(case, intervals) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations of the case's spline at its via points, each (n + 1, N).

    At the ends they are the case's boundary values.
    """
    traj = case.interpolator().trajectory(intervals)
    return traj(traj.breaks, 1), traj(traj.breaks, 2)


def ruckig_via_states(case, intervals, scale: float = 1.0, rate: float = DEFAULT_RATE,
                      tolerance: float = 1e-6, method: str | None = None) -> BaselineSummary:
    """Ruckig through the via points with the spline's own via-point states.

    Segment i runs from (P_i, c v_i, c a_i) to (P_i+1, c v_i+1, c a_i+1), time-optimal under
    every limit (Ruckig, time synchronization), with v and a the velocities and accelerations
    of the spline at ``intervals`` at its interior via points (``via_point_states``) and
    c = ``scale``; the ends keep the case's boundary states.

    Raises
    ------
    BaselineError
        Ruckig refuses a segment (a state it cannot reach within the limits) or needs a brake
        pre-profile (a scaled state beyond the limits).
    """
    V, A = via_point_states(case, intervals)
    V[1:-1] *= scale
    A[1:-1] *= scale
    label = method or (f"Ruckig 0.19.4 community through the via points with the plan's "
                       f"via-point states x {scale:g}")
    out = _ruckig_through(case, V, A, rate, tolerance, label)
    return replace(out, details={**out.details, "state_scale": float(scale)})


def _segment_durations(case, V, A) -> np.ndarray | None:
    """Ruckig's time-optimal duration of every segment for via-point states ``V``, ``A``
    (each (n + 1, N)); None when Ruckig refuses a segment or needs a brake pre-profile."""
    import ruckig

    P = np.asarray(case.via_points, dtype=float)
    n, N = P.shape[0] - 1, P.shape[1]
    generator = ruckig.Ruckig(N)
    out = np.empty(n)
    inp = ruckig.InputParameter(N)
    inp.max_velocity = case.limits.velocity.tolist()
    inp.max_acceleration = case.limits.acceleration.tolist()
    inp.max_jerk = case.limits.jerk.tolist()
    traj = ruckig.Trajectory(N)
    for i in range(n):
        inp.current_position, inp.target_position = P[i].tolist(), P[i + 1].tolist()
        inp.current_velocity, inp.target_velocity = V[i].tolist(), V[i + 1].tolist()
        inp.current_acceleration, inp.target_acceleration = A[i].tolist(), A[i + 1].tolist()
        try:
            result = generator.calculate(inp, traj)
        except (RuntimeError, ruckig.RuckigError):  # input it refuses outright
            return None
        if result not in (ruckig.Result.Working, ruckig.Result.Finished) or any(
                prof.brake.duration > 0 for prof in traj.profiles[0]):
            return None
        out[i] = traj.duration
    return out


def ruckig_scaled_states(case, intervals, scales=None, rate: float = DEFAULT_RATE,
                         tolerance: float = 1e-6) -> BaselineSummary:
    """``ruckig_via_states`` with the one scale factor c of the plan's via-point states that
    gives the shortest total duration Ruckig can reach.

    c is searched on ``scales`` (default 0, 0.05, ..., 4) and refined by a bounded scalar
    search around the best grid point; c = 0 is the stop-at-every-via-point motion.
    ``details["state_scale"]`` is the c found.
    """
    from scipy.optimize import minimize_scalar

    t0 = time.perf_counter()
    V0, A0 = via_point_states(case, intervals)

    def total(c: float) -> float:
        V, A = V0.copy(), A0.copy()
        V[1:-1] *= c
        A[1:-1] *= c
        d = _segment_durations(case, V, A)
        return np.inf if d is None else float(d.sum())

    grid = np.linspace(0.0, 4.0, 81) if scales is None else np.asarray(scales, dtype=float)
    values = np.array([total(c) for c in grid])
    if not np.isfinite(values).any():
        raise BaselineError("Ruckig reaches no scaled via-point state within the limits")
    k = int(np.argmin(values))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    best = grid[k]
    if hi > lo:
        r = minimize_scalar(total, bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-6})
        if np.isfinite(r.fun) and r.fun < values[k]:
            best = float(r.x)
    out = ruckig_via_states(case, intervals, best, rate, tolerance,
                            method=f"Ruckig 0.19.4 community through the via points with the "
                                   f"plan's via-point states x c, c = {best:.4g} optimized for "
                                   "the shortest duration")
    return replace(out, wall_time_s=time.perf_counter() - t0)


class _Segments:
    """Ruckig's time-optimal duration of one segment between given via-point states."""

    def __init__(self, case):
        import ruckig

        self._ruckig = ruckig
        self.P = np.asarray(case.via_points, dtype=float)
        N = self.P.shape[1]
        self.generator = ruckig.Ruckig(N)
        self.inp = ruckig.InputParameter(N)
        self.inp.max_velocity = case.limits.velocity.tolist()
        self.inp.max_acceleration = case.limits.acceleration.tolist()
        self.inp.max_jerk = case.limits.jerk.tolist()
        self.traj = ruckig.Trajectory(N)
        self._points = self.P.tolist()
        self._known: dict = {}
        self.calls = 0

    def duration(self, i: int, v0, a0, v1, a1) -> float:
        """Segment i from (P_i, v0, a0) to (P_i+1, v1, a1) (arrays of shape (N,)), s; inf when
        Ruckig refuses it or needs a brake pre-profile (a state the limits cannot hold).
        Each distinct segment is solved once (a compass search asks for about a third of
        them again); ``calls`` counts every request."""
        self.calls += 1
        v0, a0, v1, a1 = v0.tolist(), a0.tolist(), v1.tolist(), a1.tolist()
        key = (i, *v0, *a0, *v1, *a1)
        known = self._known.get(key)
        if known is not None:
            return known
        rk, inp = self._ruckig, self.inp
        inp.current_position, inp.target_position = self._points[i], self._points[i + 1]
        inp.current_velocity, inp.target_velocity = v0, v1
        inp.current_acceleration, inp.target_acceleration = a0, a1
        try:
            result = self.generator.calculate(inp, self.traj)
        except (RuntimeError, rk.RuckigError):
            result = None
        if result not in (rk.Result.Working, rk.Result.Finished) or any(
                prof.brake.duration > 0 for prof in self.traj.profiles[0]):
            out = np.inf
        else:
            out = float(self.traj.duration)
        self._known[key] = out
        return out


MAX_RUCKIG_CALLS = 50_000
"""``ruckig_optimized_states`` stops its search after this many Ruckig calls over all starts
(about 1 s; the paper's case converges in under 20,000, a 20-interval path needs more and is
reported ``converged`` False)."""
SCREEN_STEP = 1 / 64
"""Every start is searched down to this step (in units of the limits); only the best one goes
on to ``min_step`` (on the paper's case and random 6-via-point paths the best start at this
step is the best at 1e-5, and the screening halves the Ruckig calls)."""


def _compass(seg: _Segments, X: np.ndarray, D: np.ndarray, limit: np.ndarray, h: float,
             min_step: float, stop_at: int) -> float:
    """Compass search over the interior via-point states ``X`` (2, n + 1, N), in place, with
    the segment durations ``D`` (n,) kept current: from step ``h`` down to ``min_step`` (in
    units of ``limit`` (2, N)) or until ``seg.calls`` reaches ``stop_at``. Returns the step
    reached (below ``min_step`` when converged)."""
    n, N = D.size, X.shape[2]
    while h >= min_step and seg.calls < stop_at:
        moved = False
        for k in range(1, n):
            for c in range(2):
                for j in range(N):
                    lim = float(limit[c, j])
                    for sign in (1.0, -1.0):
                        old = float(X[c, k, j])
                        new = min(max(old + sign * h * lim, -lim), lim)
                        if new == old:
                            continue
                        X[c, k, j] = new
                        left = seg.duration(k - 1, X[0, k - 1], X[1, k - 1], X[0, k], X[1, k])
                        right = seg.duration(k, X[0, k], X[1, k], X[0, k + 1], X[1, k + 1])
                        if left + right < D[k - 1] + D[k] - 1e-12:
                            D[k - 1], D[k] = left, right
                            moved = True
                            break
                        X[c, k, j] = old
        if not moved:
            h /= 2
    return h


def ruckig_optimized_states(case, starts, rate: float = DEFAULT_RATE, tolerance: float = 1e-6,
                            step: float = 0.25, min_step: float = 1e-5,
                            max_calls: int = MAX_RUCKIG_CALLS) -> BaselineSummary:
    """Ruckig through the via points with every interior velocity and acceleration optimized
    for the shortest total duration: the strongest time-optimal reference the community
    edition allows (each segment is Ruckig's own time-optimal jerk-limited profile).

    A compass search (derivative-free) over the 2 (n - 1) N via-point states, each within
    |v| <= v_max and |a| <= a_max of its joint: every state in turn moves by +-step (in units
    of its limit) when that shortens the two segments it joins; when no move helps, the step
    halves, down to ``min_step``. Run from each of ``starts`` (a list of ``(V, A)`` pairs,
    each (n + 1, N); their end rows are the case's boundary states, kept) down to
    ``SCREEN_STEP``; the shortest of them goes on to ``min_step``. A state Ruckig refuses
    counts as infinitely slow. The screening of each start may spend ``max_calls`` / (2 x
    starts) Ruckig calls, the whole search ``max_calls``; a search stopped by that budget is
    marked ``converged`` False.

    ``details``: ``starts``, ``start_durations``, ``screened_durations`` (each start's at
    ``SCREEN_STEP``), ``ruckig_calls``, ``converged``, ``via_velocities``,
    ``via_accelerations``.
    """
    t0 = time.perf_counter()
    n = case.n_intervals
    limit = np.stack([case.limits.velocity, case.limits.acceleration])  # (2, N)
    seg = _Segments(case)
    searches, start_durations = [], []
    screen = max(SCREEN_STEP, min_step)
    screen_calls = max(1, int(max_calls) // (2 * max(len(starts), 1)))
    for V0, A0 in starts:
        X = np.stack([np.asarray(V0, dtype=float), np.asarray(A0, dtype=float)])  # (2, n+1, N)
        X[:, 1:-1] = np.clip(X[:, 1:-1], -limit[:, None], limit[:, None])
        D = np.array([seg.duration(i, X[0, i], X[1, i], X[0, i + 1], X[1, i + 1])
                      for i in range(n)])
        start_durations.append(float(D.sum()))
        if np.all(np.isfinite(D)):
            h = _compass(seg, X, D, limit, step, screen, seg.calls + screen_calls)
            searches.append((float(D.sum()), h, X, D))
    if not searches:
        raise BaselineError("Ruckig reaches none of the start via-point states")
    _, h, X, D = min(searches, key=lambda s: s[0])
    h = _compass(seg, X, D, limit, h, min_step, max_calls)
    V, A = X
    out = _ruckig_through(case, V, A, rate, tolerance,
                          "Ruckig 0.19.4 community through the via points, every via-point "
                          "velocity and acceleration optimized for the shortest duration "
                          "(compass search, several starts)")
    return replace(out, wall_time_s=time.perf_counter() - t0,
                   details={**out.details, "starts": len(starts),
                            "start_durations": start_durations,
                            "screened_durations": [s[0] for s in searches],
                            "ruckig_calls": seg.calls, "converged": bool(h < min_step),
                            "via_velocities": V.tolist(),
                            "via_accelerations": A.tolist()})


def _ruckig_through(case, V, A, rate: float, tolerance: float, method: str) -> BaselineSummary:
    """Ruckig through the via points with the states ``V``, ``A`` (each (n + 1, N)) there:
    the exact summary and sampled motion (see ``ruckig_baseline``)."""
    import ruckig

    P = np.asarray(case.via_points, dtype=float)
    n, N = P.shape[0] - 1, P.shape[1]
    ok = (ruckig.Result.Working, ruckig.Result.Finished)
    start = time.perf_counter()
    generator = ruckig.Ruckig(N)
    segments = []
    for i in range(n):
        inp = ruckig.InputParameter(N)
        inp.current_position = P[i].tolist()
        inp.current_velocity = V[i].tolist()
        inp.current_acceleration = A[i].tolist()
        inp.target_position = P[i + 1].tolist()
        inp.target_velocity = V[i + 1].tolist()
        inp.target_acceleration = A[i + 1].tolist()
        inp.max_velocity = case.limits.velocity.tolist()
        inp.max_acceleration = case.limits.acceleration.tolist()
        inp.max_jerk = case.limits.jerk.tolist()
        traj = ruckig.Trajectory(N)
        try:
            result = generator.calculate(inp, traj)
        except (RuntimeError, ruckig.RuckigError) as exc:
            raise BaselineError(f"ruckig refused segment {i} (P{i} -> P{i + 1}): {exc}") from None
        if result not in ok:
            raise BaselineError(f"ruckig failed on segment {i} (P{i} -> P{i + 1}): {result}")
        segments.append(traj)
    wall = time.perf_counter() - start

    durations = np.array([s.duration for s in segments])
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    total = float(starts[-1])
    # Phases per segment and joint, exact: boundaries (8,), start states (8,), jerks (7,).
    ends, p0, v0, a0 = (np.empty((n, N, 8)) for _ in range(4))
    jerk = np.empty((n, N, 7))
    for i, traj in enumerate(segments):
        for j, prof in enumerate(traj.profiles[0]):
            if prof.brake.duration > 0 or prof.accel.duration > 0:
                raise BaselineError(f"ruckig needs a brake pre-profile on segment {i} (a "
                                    "via-point state beyond what the limits allow)")
            ends[i, j] = np.concatenate([[0.0], np.cumsum(prof.t)])
            p0[i, j], v0[i, j], a0[i, j], jerk[i, j] = prof.p, prof.v, prof.a, prof.j
            if abs(ends[i, j, -1] - durations[i]) > 1e-9 * max(durations[i], 1):
                raise BaselineError(f"ruckig profile of joint {j} does not span segment {i}")
    widths = np.diff(ends, axis=2)
    jerk_sq = np.sum(widths * jerk**2, axis=(0, 2))  # (N,)
    max_jerk = np.max(np.where(widths > 0, np.abs(jerk), 0.0), axis=(0, 2))
    # Exact maxima: |a| is piecewise linear (peaks at phase boundaries), v piecewise quadratic
    # (peaks at boundaries or where a = 0 inside a phase).
    max_acc = np.max(np.abs(a0), axis=(0, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(jerk != 0, -a0[..., :7] / jerk, -1.0)
    inside = (tv > 0) & (tv < widths)
    v_vertex = np.where(inside, v0[..., :7] - 0.5 * a0[..., :7] ** 2 / np.where(
        jerk != 0, jerk, 1.0), 0.0)
    max_vel = np.maximum(np.max(np.abs(v0), axis=(0, 2)), np.max(np.abs(v_vertex), axis=(0, 2)))

    t = _sample_times(total, rate, extra=starts)
    seg = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, n - 1)
    tau = np.minimum(t - starts[seg], durations[seg])
    q, dq, ddq, dddq = (np.empty((t.size, N)) for _ in range(4))
    for j in range(N):
        # Phase k of segment i for every sample (right-continuous, last phase closed).
        k = np.empty(t.size, dtype=int)
        for i in range(n):
            rows = seg == i
            k[rows] = np.searchsorted(ends[i, j], tau[rows], side="right") - 1
        k = np.clip(k, 0, 6)
        d = tau - ends[seg, j, k]
        jj, aa, vv, pp = jerk[seg, j, k], a0[seg, j, k], v0[seg, j, k], p0[seg, j, k]
        q[:, j] = pp + d * (vv + d * (aa / 2 + d * jj / 6))
        dq[:, j] = vv + d * (aa + d * jj / 2)
        ddq[:, j] = aa + d * jj
        dddq[:, j] = jj

    checks = _limit_check(case.limits, dq, ddq, dddq, tolerance)
    details = {
        "segment_durations": durations.tolist(),
        "segment_starts": starts.tolist(),
        **checks,
        "tolerance": tolerance,
        "max_jerk_source": "max_jerk",
        "jerk_squared_integral": jerk_sq.tolist(),
        "jerk_squared_integral_note": "exact: sum over phases of duration * jerk**2",
        "sample_rate": rate,
    }
    return BaselineSummary(
        method=method,
        total_time=total,
        max_velocity=max_vel,
        max_acceleration=max_acc,
        max_jerk=max_jerk,
        mean_jerk_squared=mean_over(float(np.sum(jerk_sq)), total),
        feasible=bool(checks["velocity_within_limits"] and checks["acceleration_within_limits"]
                      and checks["jerk_within_limits"]),
        wall_time_s=wall,
        details=details,
        motion=Motion(t, q, dq, ddq, dddq),
    )
