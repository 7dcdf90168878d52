"""The constrained problem in the spline family, solved by SLSQP with exact gradients.

Eq. (1) without its penalty term, with the limits as constraints instead:

    minimize   cost(h)   subject to   max_i |q_j^(g)| <= limit_j^(g) on every segment i,
                                      lo_j <= q_j <= hi_j on every segment (``[limits] position``),
                                      interval_bounds,  [sum(h) = T]

with ``cost`` one of ``COSTS``: Eq. (1)'s time and jerk terms, the total time T, or the mean
squared jerk sum_j integral q_j'''^2 dt / T. Gradients and constraint Jacobians are exact
(``Interpolator.segment_maxima_band_gradients``, ``jerklib.position_extrema``); scipy's SLSQP
solves it. The cost's gradient needs no Jacobian (the jerk integral's derivative is O(n):
``Interpolator.segment_maxima_and_jerk_gradient``), and the Jacobian is built only when SLSQP
asks for constraint rows (with position or torque limits, at every evaluation, as those rows'
values come with it).
Constraints are per segment, joint and kind, written as ``1 - utilization >= 0``, so every row is
scaled alike.

Choices where nothing is given:

- Eq. (1) and the mean squared jerk without a total time are first minimized within the
  interval bounds alone (L-BFGS-B, O(n) per iteration), and SLSQP starts there; with a total
  time it starts at ``x0``. Either way its variables are scaled by 1 / sqrt of the cost's
  Hessian diagonal at its start, so that its quasi-Newton update begins near the true
  curvature (501 via points: about 20 SLSQP iterations); the minimum time, a linear cost, by
  Eq. (1)'s. The cost is divided by its value where SLSQP starts, so that its ``ftol`` is
  relative. When the route through the unconstrained minimum ends infeasible (it can end far
  beyond limits no timing meets), SLSQP from ``x0`` itself runs too, and the end nearer
  feasibility is returned.
- A long path has 3 n N rows (9,000 at 501 via points), most far from their limits, and
  SLSQP's dense subproblem grows with their number. Above ``ALL_ROWS`` rows, SLSQP sees only a
  working set: the rows at ``SCREEN`` utilization or more where it starts; after it converges,
  the rows at that utilization there join and it restarts from its point, until no row left
  out is violated (at most ``WORKING_SET_ROUNDS`` rounds). The working set never changes the
  answer's feasibility: every result is checked on all rows (``feasible``).
- Each segment's maximum is not differentiable where its arg-max switches; there the
  gradient is one-sided (see ``segment_maxima_gradients``). SLSQP copes in practice; multiple
  starts guard against a start that stalls at such a kink.
"""

import warnings
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import Bounds
from scipy.optimize import minimize as scipy_minimize

from jerklib import input_caps
from jerklib.case import Case, ObjectiveSettings
from jerklib.dynamics import segment_torque_gradients
from jerklib.errors import InputError
from jerklib.position_extrema import segment_position_extrema_gradients

__all__ = ["COSTS", "ConstrainedProblem", "LocalResult", "default_starts", "min_time_start",
           "solve", "starts", "stretched_per_segment"]

# eq1: K_T N T + elastic K_J sum_j integral q_j'''^2 dt / T (Eq. (1) without penalty);
# time: T; jerk: sum_j integral q_j'''^2 dt / T (deg^2/s^6).
COSTS = ("eq1", "time", "jerk")

ALL_ROWS = 600  # problems with at most this many rows give SLSQP all of them
SCREEN = 0.9  # utilization from which a row joins the working set of a larger problem
WORKING_SET_ROUNDS = 8
WINDOW, OVERLAP = 60, 10  # intervals of a window of ``min_time_start``, and of its margins
COLORS = 12  # intervals differenced at once: every COLORS-th
MAXITER = 300
FTOL = 1e-12
VIOLATION_TOL = 1e-9  # a row whose utilization exceeds 1 by more counts as violated
# SLSQP keeps every utilization at most 1 - MARGIN: its last point meets its constraints only
# to its own tolerance, and a position limit cannot be repaired by stretching afterwards.
MARGIN = 1e-9


@dataclass(frozen=True, eq=False)
class LocalResult:
    """One local solve.

    Attributes
    ----------
    x : ndarray, shape (n,)
        SLSQP's last point, within the interval bounds.
    fun : float
        The cost at ``x`` (unscaled).
    max_utilization : float
        The largest utilization of any row at ``x`` (1.0 at a limit).
    success : bool
        SLSQP's own report.
    nit : int
        Iterations: L-BFGS-B's (the unconstrained step), then SLSQP's (all working-set rounds),
        of the route returned.
    iterates : ndarray, shape (nit, n)
        The iterates, in order.
    """

    x: np.ndarray
    fun: float
    max_utilization: float
    success: bool
    nit: int
    iterates: np.ndarray

    @property
    def feasible(self) -> bool:
        return self.max_utilization <= 1 + VIOLATION_TOL


class ConstrainedProblem:
    """Cost, gradient, constraint rows and Jacobian of one case at one timing.

    Parameters
    ----------
    case : Case
    objective : ObjectiveSettings, optional
        Weights and interval bounds; default ``case.objective``.
    cost : {"eq1", "time", "jerk"}
        See ``COSTS``.
    total_time : float, optional
        Adds the equality constraint sum(h) = total_time, s.

    The rows, in order: velocity, acceleration, jerk (each n x N, segment-major), then, with
    position limits, the upper and the lower end of the range (each n x N), then, with torque
    limits, max |tau_j| / torque_j per segment (n x N; ``jerklib.dynamics``: the maxima by a
    grid and a local search, the Jacobian analytic at the maximizing point).
    """

    def __init__(self, case: Case, objective: ObjectiveSettings | None = None,
                 cost: str = "eq1", total_time: float | None = None):
        if cost not in COSTS:
            raise InputError(f"cost must be one of {', '.join(COSTS)}, got {cost!r}")
        self.case, self.cost, self.total_time = case, cost, total_time
        self.weights = objective or case.objective
        self.interpolator, self.bounds = case.interpolator(), self.weights.interval_bounds
        self._limits = case.limits.stacked()  # (3, N)
        ranges = case.limits.position
        if ranges is not None:
            self._centre, self._half = ranges.mean(axis=1), (ranges[:, 1] - ranges[:, 0]) / 2
        n, N = case.n_intervals, case.n_joints
        self.n_rows = (3 + 2 * (ranges is not None) + (case.limits.torque is not None)) * n * N
        input_caps.check_memory(8 * 2 * self.n_rows * n, f"the constraint Jacobian of {n} "
                                                        f"intervals and {N} joints")
        self._x, self.nfev = None, 0

    def _evaluate(self, x: np.ndarray) -> None:
        """The cost, its gradient and every row's utilization at ``x``; the Jacobian waits
        for ``utilization_jacobian`` (SLSQP asks for the working set's rows only)."""
        if self._x is not None and np.array_equal(x, self._x):
            return
        h = np.clip(np.asarray(x, dtype=float), *input_caps.INTERVAL_RANGE)
        m, dS = self.interpolator.segment_maxima_and_jerk_gradient(h)  # dS: (N, n)
        T, S, dS = float(m.total_time), float(m.jerk_squared_integral.sum()), dS.sum(axis=0)
        w = self.weights  # cost = k_T T + k_S S / T
        k_T, k_S = {"time": (1.0, 0.0), "jerk": (0.0, 1.0)}.get(
            self.cost, (w.k_t * self.case.n_joints, w.elastic * w.k_j))
        f, df = k_T * T + k_S * S / T, k_T + k_S * (dS / T - S / T**2)
        maxima = (m.max_velocity, m.max_acceleration, m.max_jerk)
        util = [(v / lim).ravel() for v, lim in zip(maxima, self._limits, strict=True)]
        self._x, self._h, self._lanes = np.array(x, dtype=float), h, None
        if self.case.limits.position is not None or self.case.limits.torque is not None:
            util += self._gradients()  # these rows' values come with their gradients
        self.f, self.df, self.util = f, df, np.concatenate(util)
        self.nfev += 1

    def _gradients(self) -> list[np.ndarray]:
        """The Jacobian's lanes at the last point (``_lanes``, (rows, W)); returns the
        position and torque rows' utilizations."""
        h, N, util = self._h, self.case.n_joints, []
        # each segment's derivatives by the intervals near it (the rest below 1e-17 relative)
        band = self.interpolator.segment_maxima_band_gradients(h)
        lanes = [g / lim[:, None] for g, lim in zip(band.maxima, self._limits, strict=True)]
        if self.case.limits.position is not None:
            q_min, q_max, d_min, d_max = segment_position_extrema_gradients(
                self.interpolator, h, band)
            util += [((q_max - self._centre) / self._half).ravel(),
                     ((self._centre - q_min) / self._half).ravel()]
            lanes += [d_max / self._half[:, None], -d_min / self._half[:, None]]
        if self.case.limits.torque is not None:  # torque rows: a separate block, last
            tau, dtau = segment_torque_gradients(self.case.robot, self.interpolator, h)
            util.append((tau / self.case.limits.torque).ravel())
            dtau = dtau.reshape(h.size, N, h.size) / self.case.limits.torque[:, None]
            # the same band as the kinematic rows
            lanes.append(np.take_along_axis(dtau, band.columns[:, None, :], axis=2)
                         * band.valid[:, None, :])
        self._band, self._lanes = band, np.concatenate([d.reshape(-1, d.shape[-1]) for d in lanes])
        return util

    def value(self, x) -> float:
        """The cost at ``x`` (shape (n,))."""
        self._evaluate(x)
        return self.f

    def gradient(self, x) -> np.ndarray:
        """d cost / dh, shape (n,)."""
        self._evaluate(x)
        return self.df

    def utilization(self, x) -> np.ndarray:
        """Every row's utilization (max / limit; 1.0 at a limit), shape (n_rows,)."""
        self._evaluate(x)
        return self.util

    def utilization_jacobian(self, x, rows=None) -> np.ndarray:
        """d utilization / dh of ``rows`` (indices; default all), shape (len(rows), n).

        Each row's derivatives are kept by the intervals near its segment only (a band,
        ``segment_maxima_band_gradients``); just the rows asked for are spread into the dense
        matrix."""
        self._evaluate(x)
        if self._lanes is None:
            self._gradients()
        rows = np.arange(self.n_rows) if rows is None else np.asarray(rows)
        n, N = self.case.n_intervals, self.case.n_joints
        segment = (rows % (n * N)) // N
        columns, valid = self._band.columns[segment], self._band.valid[segment]  # (k, W)
        out = np.zeros((rows.size, n))
        out[np.broadcast_to(np.arange(rows.size)[:, None], valid.shape)[valid],
            columns[valid]] = self._lanes[rows][valid]
        return out


def solve(problem: ConstrainedProblem, x0, maxiter: int = MAXITER,
          unconstrained: bool = True) -> LocalResult:
    """SLSQP on ``problem`` from ``x0`` (shape (n,), clipped into the interval bounds).

    See the module docstring for the ``unconstrained`` first step (when that route ends
    infeasible, SLSQP from ``x0`` itself runs too, and the end nearer feasibility is kept) and
    the working set.
    """
    lo, hi = problem.bounds
    n, x = problem.case.n_intervals, np.clip(np.asarray(x0, dtype=float), lo, hi)
    iterates, nit, success, T = [], 0, False, problem.total_time
    stepped = unconstrained and problem.cost != "time" and T is None
    if stepped:  # first the cost's minimum within the bounds alone
        f0 = max(abs(problem.value(x)), 1e-300)
        res = scipy_minimize(lambda h: problem.value(h) / f0, x, method="L-BFGS-B",
                             jac=lambda h: problem.gradient(h) / f0, bounds=Bounds(lo, hi),
                             callback=iterates.append,
                             options={"maxiter": 10 * MAXITER, "ftol": 1e-15, "gtol": 1e-12})
        x, nit = np.clip(res.x, lo, hi), int(res.nit)
    scale = 1.0 / max(abs(problem.value(x)), 1e-300)
    # a linear cost has no curvature of its own: Eq. (1)'s in its place
    s = _curvature_scales(ConstrainedProblem(problem.case, problem.weights)
                          if problem.cost == "time" else problem, x)
    rows = problem.utilization(x) >= (SCREEN if problem.n_rows > ALL_ROWS else 0.0)
    cons = [] if T is None else [{"type": "eq", "fun": lambda y: np.array([(y @ s - T) / T]),
                                  "jac": lambda y: (s / T)[None]}]
    for _ in range(WORKING_SET_ROUNDS):
        index = np.flatnonzero(rows)
        ineq = [{"type": "ineq",
                 "fun": lambda y, i=index: 1 - MARGIN - problem.utilization(y * s)[i],
                 "jac": lambda y, i=index: -problem.utilization_jacobian(y * s, i) * s}]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = scipy_minimize(
                lambda y: scale * problem.value(y * s), x / s,
                jac=lambda y: scale * s * problem.gradient(y * s),
                method="SLSQP", bounds=list(zip(lo / s, hi / s, strict=True)),
                constraints=cons + ineq * bool(index.size),
                callback=lambda yk: iterates.append(np.clip(yk * s, lo, hi)),
                options={"maxiter": maxiter, "ftol": FTOL})
        x = np.clip(res.x * s, lo, hi)
        nit, success = nit + int(res.nit), bool(res.success)
        util = problem.utilization(x)
        if not (~rows & (util > 1 + VIOLATION_TOL)).any():  # no row left out is violated
            break
        rows |= util >= SCREEN
    out = LocalResult(x=x, fun=float(problem.value(x)), max_utilization=float(util.max()),
                      success=success, nit=nit, iterates=np.reshape(iterates, (-1, n)))
    return out if out.feasible or not stepped else min(
        out, solve(problem, x0, maxiter, unconstrained=False), key=lambda r: r.max_utilization)


def _curvature_scales(problem: ConstrainedProblem, h) -> np.ndarray:
    """SLSQP's variable scales at ``h``: 1 / sqrt of the Hessian diagonal of the cost divided by
    its value there, by central differences of the exact gradient, every ``COLORS``-th interval
    at once (the coupling between intervals that far apart is below 1e-4 of the diagonal);
    ``h`` itself where that is not positive."""
    d = np.zeros_like(h)
    for c in range(COLORS):
        step = np.where(np.arange(h.size) % COLORS == c, 1e-5 * h, 0.0)
        d[c::COLORS] = (problem.gradient(h + step) - problem.gradient(h - step))[c::COLORS]
    d /= 2e-5 * h * max(abs(problem.value(h)), 1e-300)
    return np.divide(1.0, np.sqrt(np.abs(d)), out=h.copy(), where=d > 0)


def default_starts(n_intervals: int) -> int:
    """Starts of a multi-start solve by default: 4 up to 50 intervals, 2 up to 149, 1 beyond
    (two independent starts agree to about 1e-11 on long paths, ``docs/performance.md``); pass
    ``starts`` for more."""
    return 4 if n_intervals <= 50 else 2 if n_intervals < 150 else 1


def starts(case: Case, objective: ObjectiveSettings | None, count: int,
           rng: np.random.Generator) -> list[np.ndarray]:
    """``count`` start timings, each shape (n,), within the interval bounds.

    The case's reference timing (when given), uniform intervals in the middle of the bounds,
    then uniform random draws from ``rng``.
    """
    lo, hi = (objective or case.objective).interval_bounds
    out = [] if case.reference_intervals is None else [np.clip(case.reference_intervals, lo, hi)]
    out.append(np.full(case.n_intervals, 0.5 * (lo + hi)))
    while len(out) < count:
        out.append(rng.uniform(lo + 0.1 * (hi - lo), hi, case.n_intervals))
    return out[:count]


def min_time_start(case: Case, objective: ObjectiveSettings | None, intervals) -> tuple:
    """A start for the minimum time: ``stretched_per_segment``, then on a path of more than
    2 ``WINDOW`` intervals the minimum time of overlapping windows of ``WINDOW`` intervals,
    each at rest at its inner ends and kept but for ``OVERLAP`` intervals there (the spline's
    coupling decays about 0.43x per interval); a window that ends infeasible keeps the
    stretched start. ``(start, iterations)``: shape (n,) like ``intervals``, and the windows'
    SLSQP iterations."""
    weights, h = objective or case.objective, stretched_per_segment(case, intervals)
    n, step, out, nit = case.n_intervals, WINDOW - 2 * OVERLAP, h.copy(), 0
    for a in range(0, n, step) if n > 2 * WINDOW else ():
        i, j = max(a - OVERLAP, 0), min(a + step + OVERLAP, n)
        ends = {k: v for k, v in case.boundary.items()
                if (i == 0 and k.startswith("start")) or (j == n and k.startswith("end"))}
        window = replace(case, via_points=case.via_points[i:j + 1], reference_intervals=None,
                         boundary=ends)
        r = solve(ConstrainedProblem(window, weights, cost="time"), h[i:j])
        out[a:a + step] = r.x[a - i:a - i + step] if r.feasible else h[a:a + step]
        nit += r.nit
    return out, nit


def stretched_per_segment(case: Case, intervals, rounds: int = 10) -> np.ndarray:
    """A start near the minimum time: each interval scaled by its own segment's utilization.

    Each round multiplies h_i by max over joints of (u_v, u_a^(1/2), u_j^(1/3)) of segment i
    (the factor that would put that segment at its limits were it alone; neighbours move it
    again, hence rounds), clipped into the interval bounds. Shape (n,) in and out.
    """
    lo, hi = case.objective.interval_bounds
    interp, lim = case.interpolator(), case.limits.stacked()
    h = np.clip(np.asarray(intervals, dtype=float), lo, hi)
    for _ in range(rounds):
        m = interp.segment_maxima(h[None])[0]  # (n, N)
        factor = np.maximum.reduce([(m.max_velocity / lim[0]).max(axis=1),
                                    np.sqrt((m.max_acceleration / lim[1]).max(axis=1)),
                                    np.cbrt((m.max_jerk / lim[2]).max(axis=1))])
        h = np.clip(h * np.where(factor > 0, factor, 1.0), lo, hi)
    return h
