"""Ask/tell base class shared by the seven optimizers, and the `minimize` loops.

Every strategy holds its state with a leading runs axis: positions have shape ``(R, pop, dim)``.
A single run (``seed=...``) is the case ``R = 1`` and its public arrays drop that axis; a batch of
runs (``seeds=[...]``) keeps it. Run ``r`` draws its random numbers from its own
``numpy.random.Generator`` (one call per run per kind of draw, into its row of the batch's
array), and the arithmetic is batched over all runs, so run ``r`` of a batch is bit-identical to
a single run with ``seed=seeds[r]``.

The loop is::

    X = strategy.ask()      # (pop, dim) points inside [lower, upper]
    strategy.tell(fun(X))   # (pop,) objective values; NaN and +-inf count as +inf (worst)

The first ``ask`` returns the uniform random initial population; each later ``ask`` applies one
step of the algorithm's update rule. Most algorithms evaluate their population once per
iteration (`steps_per_iteration` = 1): a run is ``iters`` iterations after the initial
population, i.e. ``pop * (iters + 1)`` evaluations. MPA evaluates twice per iteration, as
``MPA.m`` does (`steps_per_iteration` = 2): with the default ``budget="iterations"`` its
``iters`` iterations take ``2 iters`` steps, ``pop * (2 iters + 1)`` evaluations; with
``budget="evaluations"`` the run is cut to ``iters`` steps (``iters / 2`` iterations), the
evaluation budget of the others. Every proposed point is clipped to the box (as in the
reference codes); the update rules never loop over agents in Python.

Conventions shared by the subclasses: the update of iteration ``t`` (``t = 0 .. iters-1``) uses
its schedules at ``t`` with ``t_max = iters`` (Mirjalili's codes evaluate the schedules at
``t = 0 .. Max_iter-1`` in the same way). Where a reference code updates agents one after the
other and later agents see earlier agents' new positions (a random whale in WOA), the whole
population is updated at once from the positions at the start of the iteration. HHO is the
exception: it follows ``HHO.m``'s hawk-by-hawk moves and evaluates each rapid dive on the spot,
so its asks hold (R, m, dim) points, ragged in a batch (padding rows marked by `_numbers`), and
its evaluations per run vary (`jerklib.optimizers.hho`).
"""

import math
import numbers
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from jerklib import input_caps
from jerklib.errors import InputError
from jerklib.validation import finite_array, show

SeedLike = int | np.random.SeedSequence | np.random.Generator | None


@dataclass(frozen=True)
class OptimizeResult:
    """Outcome of one optimizer run.

    Attributes
    ----------
    x : ndarray, shape (dim,)
        Best point found (inside the bounds).
    fun : float
        Objective value at `x` (``inf`` if every evaluation was non-finite).
    history : ndarray, shape (iters,)
        Best-so-far value after each iteration (the initial population is not an entry); with
        ``budget="evaluations"`` after each step.
    nfev : int
        Number of objective evaluations, ``pop * (steps + 1)`` (``steps = iters`` except for
        MPA under ``budget="iterations"``, ``2 iters``; HHO under ``budget="iterations"``:
        ``pop * (iters + 1)`` plus its rapid dives' points, different for every run).
    algorithm : str
        Registry name of the algorithm.
    seed : int, SeedSequence, Generator or None
        The seed the run was started from, as given.
    nit : int
        Number of iterations done.
    params : dict
        The algorithm parameters of the run, defaults included.
    budget : str
        What ``iters`` counted (`BUDGETS`).
    """

    x: np.ndarray
    fun: float
    history: np.ndarray
    nfev: int
    algorithm: str
    seed: Any = None
    nit: int = 0
    params: dict = field(default_factory=dict)
    budget: str = "iterations"


BUDGETS = ("iterations", "evaluations")  # what iters counts: reference iterations, or steps


def _as_bounds(lower, upper, runs: int | None) -> tuple[np.ndarray, np.ndarray]:
    """The box as (dim,) arrays, or for a batch of `runs` given (runs, dim) as (runs, 1, dim)."""
    lo, hi = (np.atleast_1d(finite_array(b, n)) for b, n in ((lower, "lower"), (upper, "upper")))
    rows = () if runs is None else (runs,)
    if lo.shape != hi.shape or 0 in lo.shape or lo.shape[:-1] not in ((), rows):
        raise InputError(f"lower has shape {np.shape(lower)} and upper has shape "
                         f"{np.shape(upper)}; expected two arrays of shape (dim,)"
                         + (f" or, a box per run, ({runs}, dim)" if rows else ""))
    if np.any(lo >= hi):
        i = np.unravel_index(np.argmax(lo >= hi), lo.shape)
        at = ", ".join(map(str, i))
        raise InputError(f"lower[{at}] = {lo[i]:g} is not below upper[{at}] = {hi[i]:g}; "
                         "expected lower < upper")
    return (lo, hi) if lo.ndim == 1 else (lo[:, None], hi[:, None])


def _check_int(name: str, value, minimum: int, why: str, cap: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InputError(f"{name} must be an integer, got {show(value, 40)}")
    if value < minimum:
        raise InputError(f"{name} = {value} is too small; expected {name} >= {minimum}{why}")
    return input_caps.check_count(name, int(value), cap)


def check_seed(seed, name: str = "seed") -> SeedLike:
    """``seed`` if it is a valid seed of one run, else ``InputError`` naming ``name``.

    Valid: an integer in [0, ``jerklib.input_caps.MAX_SEED``] (not a bool), a
    ``numpy.random.SeedSequence``, a ``numpy.random.Generator``, or None (fresh entropy).
    """
    if seed is None or isinstance(seed, np.random.SeedSequence | np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) \
            or not 0 <= seed <= input_caps.MAX_SEED:
        raise InputError(f"{name} must be an integer in [0, 2**63 - 1], a numpy SeedSequence "
                         f"or Generator, or None; got {show(seed, 40)}")
    return int(seed)


def _check_seeds(seeds) -> list[SeedLike]:
    if isinstance(seeds, str | bytes) or not isinstance(seeds, Iterable):
        raise InputError(f"seeds must be a sequence of seeds, one per run; got "
                         f"{type(seeds).__name__}")
    if not hasattr(seeds, "__len__"):  # a range(10**8) is counted before it is listed
        seeds = list(seeds)
    _check_int("runs (len(seeds))", len(seeds), 1, "", "MAX_RUNS")
    return [check_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]


class Strategy:
    """Base class: population, best-so-far, iteration count, NaN-as-worst, batching over runs.

    Parameters
    ----------
    lower, upper : array_like, shape (dim,), or (R, dim) for a batch of R runs
        Box bounds, ``lower < upper`` elementwise; (R, dim): run r's box is row r (kept as
        shape (R, 1, dim)).
    pop : int
        Population size.
    iters : int
        Number of iterations (the schedules run over ``t = 0 .. iters-1``).
    seed : int, SeedSequence, Generator or None
        Seed of a single run (ignored when `seeds` is given).
    seeds : iterable of seeds, optional
        Seeds of ``R = len(seeds)`` independent runs advanced together; then `ask` returns
        shape ``(R, pop, dim)``, `tell` takes ``(R, pop)``, `best_x` is ``(R, dim)``.
    budget : {"iterations", "evaluations"}
        What `iters` counts. "iterations" (default): iterations of the reference code, however
        many evaluations each takes. "evaluations": ``pop * (iters + 1)`` evaluations for every
        algorithm (only MPA, two evaluations per iteration, differs: ``iters / 2`` iterations).
    **params
        Algorithm parameters; the valid names and defaults are in the subclass's `defaults`,
        their ranges in `ranges` and `choices` (`check_param`).

    Raises
    ------
    InputError
        One line naming the argument: bounds, ``pop`` and ``iters`` (integers, at most
        ``jerklib.input_caps.MAX_POPULATION`` and ``MAX_ITERATIONS``), parameters, seeds
        (`check_seed`; at most ``MAX_RUNS`` of them), and the estimated memory of the runs
        (``jerklib.input_caps.check_memory``), all checked before anything is allocated.

    Subclasses set `name`, `defaults`, optionally `min_pop`, `even_pop`, `ranges`, `choices`,
    and implement `_setup` (state from the evaluated initial population), `_propose` (the
    update rule) and `_accept` (state after an evaluation).
    """

    name: ClassVar[str] = ""
    defaults: ClassVar[dict[str, float]] = {}
    #: valid values of each parameter, ``(lo, hi, lo_included)``; hi is always included
    ranges: ClassVar[dict[str, tuple[float, float, bool]]] = {}
    choices: ClassVar[dict[str, tuple[float, ...]]] = {}  #: parameters with a few values
    min_pop: ClassVar[int] = 2
    even_pop: ClassVar[bool] = False  #: pop must be even (two equal subpopulations)
    #: evaluations of the population per iteration of the reference code (MPA.m: 2)
    steps_per_iteration: ClassVar[int] = 1

    @classmethod
    def check_param(cls, name: str, value, label: str | None = None) -> float:
        """``value`` as a float if it is a valid value of parameter ``name``, else
        ``InputError`` naming ``label`` (default ``name``): a finite real number (not a bool)
        within ``ranges[name]`` and one of ``choices[name]``."""
        label = label or name
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise InputError(f"{label} must be a number, got {show(value, 40)}")
        try:
            v = float(value)
        except OverflowError:
            v = math.inf
        if not math.isfinite(v):
            raise InputError(f"{label} = {show(value, 40)} is not a finite number")
        lo, hi, closed = cls.ranges.get(name, (-math.inf, math.inf, True))
        if not ((lo <= v if closed else lo < v) and v <= hi):
            raise InputError(f"{label} = {v:g} is outside {'[' if closed else '('}{lo:g}, "
                             f"{hi:g}] for {cls.name}")
        if v not in cls.choices.get(name, (v,)):
            raise InputError(f"{label} = {v:g} must be "
                             f"{' or '.join(f'{c:g}' for c in cls.choices[name])} for {cls.name}")
        return v

    def __init__(self, lower, upper, pop: int = 30, iters: int = 500, seed: SeedLike = 0, *,
                 seeds: Iterable[SeedLike] | None = None, budget: str = "iterations",
                 **params):
        self.pop = _check_int("pop", pop, self.min_pop, f" for {self.name}", "MAX_POPULATION")
        if self.even_pop and self.pop % 2:
            raise InputError(f"pop = {self.pop} is odd; {self.name} needs an even pop >= "
                             f"{self.min_pop} (two equal subpopulations)")
        self.iters = _check_int("iters", iters, 1, "", "MAX_ITERATIONS")
        if not isinstance(budget, str) or budget not in BUDGETS:
            raise InputError(f"budget = {show(budget, 40)}; valid: {', '.join(BUDGETS)}")
        self.budget = budget
        self._per_entry = self.steps_per_iteration if budget == "iterations" else 1
        self.steps = self.iters * self._per_entry  # evaluated steps after the initial one
        if unknown := sorted(set(params) - set(self.defaults)):
            raise InputError(f"unknown parameter(s) {', '.join(unknown)} for {self.name}; "
                             f"valid: {', '.join(self.defaults) or '(none)'}")
        self.params = {**self.defaults, **{k: self.check_param(k, v) for k, v in params.items()}}
        self.__dict__.update(self.params)  # self.k, self.b, ...
        self.batched = seeds is not None
        self.seeds = _check_seeds(seeds) if self.batched else [check_seed(seed)]
        self.runs = len(self.seeds)
        self.lower, self.upper = _as_bounds(lower, upper, self.runs if self.batched else None)
        self.dim = self.lower.shape[-1]
        nbytes = input_caps.optimizer_bytes(self.runs, self.pop, self.dim, self.steps)
        input_caps.check_memory(nbytes, f"{self.runs} run(s) of pop = {self.pop} x {self.dim} "
                                        f"variables over iters = {self.iters}")
        self._rngs = [np.random.default_rng(s) for s in self.seeds]
        self._rows, self._step = np.arange(self.runs), 0
        self._X: np.ndarray | None = None  # (R, pop, dim) current population
        self._F: np.ndarray | None = None  # (R, pop) its objective values
        self._asked: np.ndarray | None = None
        self._best_x = np.full((self.runs, self.dim), np.nan)
        self._best_f, self._nfev = np.full(self.runs, np.inf), np.zeros(self.runs, dtype=int)
        self._hist = np.full((self.runs, self.iters), np.nan)  # best-so-far per entry
        self._nhist = np.zeros(self.runs, dtype=int)  # entries of each run's history

    # -- hooks -------------------------------------------------------------------------------
    def _setup(self, X: np.ndarray, F: np.ndarray) -> None:
        """Initialise the algorithm state from the evaluated initial population (R, pop, dim)."""

    def _propose(self, t: int) -> np.ndarray:
        """Return the candidates of step `t` (= iteration `t` when `steps_per_iteration` is 1),
        shape (R, pop, dim) (clipped afterwards)."""
        raise NotImplementedError

    def _accept(self, X: np.ndarray, F: np.ndarray) -> None:
        """Take the evaluated candidates of one iteration; default: they replace the population."""
        self._X, self._F = X, F

    # -- random numbers, one Generator per run --------------------------------------------------
    def _random(self, *shape: int, kind: str = "random") -> np.ndarray:
        """Numbers of shape (R, *shape) drawn run by run: uniform [0, 1), or
        ``kind="standard_normal"``."""
        out = np.empty((self.runs, *shape))
        for g, run_out in zip(self._rngs, out, strict=True):  # in place: no stacked copy
            getattr(g, kind)(out=run_out)
        return out

    # -- ask / tell --------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """True once all `steps` have been told."""
        return self._step >= self.steps

    @property
    def nit(self) -> int:
        """Iterations done (entries in the history), the fewest of any run."""
        return int(self._nhist.min())

    def ask(self) -> np.ndarray:
        """Points to evaluate next.

        Returns
        -------
        ndarray, shape (pop, dim), or (R, pop, dim) for a batch of runs
            The initial population at the first call, then one iteration's candidates (HHO:
            (m, dim) or (R, m, dim), m <= pop; see `jerklib.optimizers.hho`). Asking again
            before `tell` returns the same points.

        Raises
        ------
        InputError
            When the run has finished.
        """
        if self._asked is None:
            if self._X is None:
                X = self.lower + self._random(self.pop, self.dim) * (self.upper - self.lower)
            elif self.done:
                raise InputError(f"{self.name} has finished its iters = {self.iters} iterations")
            else:
                X = self._clip(self._propose(self._step))
            self._asked = X
        return self._view(self._asked)

    def tell(self, fitness) -> None:
        """Report the objective values of the points from the last `ask`.

        Parameters
        ----------
        fitness : array_like, shape (pop,), or (R, pop) for a batch of runs
            Objective values, one per asked point (HHO asks for fewer at a time, see
            `jerklib.optimizers.hho`); NaN and +-inf are treated as +inf (worst, never the best).
        """
        if self._asked is None:
            raise InputError("tell() called before ask()")
        F = np.asarray(fitness, dtype=float)
        shape = self._asked.shape[:-1]  # (R, m)
        want = shape if self.batched else shape[1:]
        if F.shape != want:
            raise InputError(f"fitness has shape {F.shape}; expected {want} (one value per asked "
                             "point)")
        F = np.where(np.isfinite(F), F, np.inf).reshape(shape)
        X, self._asked = self._asked, None
        if self._X is None:
            self._X, self._F, self._best_x = X, F, X[:, 0].copy()  # X[:, 0]: all values inf
            self._improve(X, F)
            self._nfev += self.pop
            self._setup(X, F)
        else:
            self._told(X, F)

    def _numbers(self) -> np.ndarray:
        """The number of each row of the last ask among its run's evaluations (0 = the first
        initial point), shape (R, m); -1 marks a padding row, not evaluated (HHO)."""
        return self._nfev[:, None] + np.arange(self._asked.shape[-2])

    def _improve(self, X: np.ndarray, F: np.ndarray) -> None:
        """Best-so-far update from evaluated points X (R, m, dim), F (R, m). The first update
        also takes the best point when every value is inf: `tell` sets `_best_x` to each run's
        first initial point, argmin's pick then."""
        i = F.argmin(axis=1)
        f = F[self._rows, i]
        if (better := f < self._best_f).any():
            self._best_f = np.where(better, f, self._best_f)
            self._best_x = np.where(better[:, None], X[self._rows, i], self._best_x)

    def _record(self, runs: np.ndarray, values: np.ndarray | None = None) -> None:
        """Append `values` (default: the best so far) to the histories of `runs`."""
        self._hist[runs, self._nhist[runs]] = self._best_f[runs] if values is None else values
        self._nhist[runs] += 1

    def _told(self, X: np.ndarray, F: np.ndarray) -> None:
        """Bookkeeping after an evaluated step: best so far, `_accept`, history."""
        self._improve(X, F)
        self._accept(X, F)
        self._step += 1
        self._nfev += self.pop
        if self._step % self._per_entry == 0:
            self._record(self._rows)

    def _box(self) -> tuple[np.ndarray, np.ndarray]:
        """Each run's lower bounds and widths (upper - lower), shape (R, 1, dim) (views)."""
        shape = (self.runs, 1, self.dim)
        return np.broadcast_to(self.lower, shape), np.broadcast_to(self.upper - self.lower, shape)

    def _clip(self, X: np.ndarray) -> np.ndarray:
        X = X.clip(self.lower, self.upper)
        if (nan := np.isnan(X)).any():  # e.g. inf - inf from a heavy-tailed step: put it mid-box
            X[nan] = np.broadcast_to(0.5 * (self.lower + self.upper), X.shape)[nan]
        return X

    # -- read-outs ---------------------------------------------------------------------------
    def _view(self, a: np.ndarray | None) -> np.ndarray | None:
        return a if a is None or self.batched else a[0]

    @property
    def best_x(self) -> np.ndarray:
        """Best point so far, shape (dim,) or (R, dim); NaN before the first `tell`."""
        return self._view(self._best_x)

    @property
    def best_f(self):
        """Best objective value so far, float or shape (R,); ``inf`` before the first `tell`."""
        return self._best_f if self.batched else float(self._best_f[0])

    @property
    def population(self) -> np.ndarray | None:
        """Current population, shape (pop, dim) or (R, pop, dim); None before the first `tell`."""
        return self._view(self._X)

    def results(self) -> list[OptimizeResult]:
        """One `OptimizeResult` per run."""
        return [OptimizeResult(x=self._best_x[r].copy(), fun=float(self._best_f[r]),
                               history=self._hist[r, :self._nhist[r]].copy(), budget=self.budget,
                               nfev=int(self._nfev[r]), algorithm=self.name, seed=self.seeds[r],
                               nit=int(self._nhist[r]), params=dict(self.params))
                for r in range(self.runs)]


def levy(u: np.ndarray, v: np.ndarray, beta: float = 1.5) -> np.ndarray:
    """Mantegna's Levy-stable steps ``sigma * u / |v| ** (1 / beta)``, shape of `u` and `v`.

    `u` and `v` are standard-normal numbers of one shape; `beta` is the stability index (1.5
    in HHO and MPA); sigma is Mantegna's.
    """
    sigma = (math.gamma(1 + beta) * math.sin(math.pi * beta / 2)
             / (math.gamma((1 + beta) / 2) * beta * 2 ** ((beta - 1) / 2))) ** (1 / beta)
    return u * sigma / np.abs(v) ** (1 / beta)


def run(strategy: Strategy, fun: Callable, callback: Callable | None = None) -> Strategy:
    """Drive `strategy` through all its iterations with `fun` ((m, dim) -> (m,)).

    A batch of runs is evaluated in one call per ask with all rows stacked, run by run, shape
    (R * m, dim) (m = pop; HHO: the rows each run has ready, padding left out). A `fun` with
    a true attribute ``numbered`` is called ``fun(X, run, k)``: row j is evaluation ``k[j]``
    (from 0) of run ``run[j]`` (e.g. to draw a run's noise per evaluation, not per call).
    ``callback(nit, best_f)``, when given, is called
    once after each completed iteration (and after the initial population, ``nit = 0``).

    Raises
    ------
    InputError
        `fun` or `callback` not callable, or `fun` returning a shape other than (m,).
    """
    if not callable(fun):
        raise InputError(f"fun must be callable, got {type(fun).__name__}")
    if callback is not None and not callable(callback):
        raise InputError(f"callback must be callable, got {type(callback).__name__}")
    last = None
    while not strategy.done:
        X, k = strategy.ask(), strategy._numbers()
        keep = k >= 0  # HHO's batches pad the runs that have fewer points ready
        rows = X.reshape(-1, strategy.dim)[keep.ravel()]
        F = np.asarray(fun(rows, *np.nonzero(keep)[:1], k[keep]) if getattr(fun, "numbered", 0)
                       else fun(rows), dtype=float)
        if F.shape != rows.shape[:1]:
            raise InputError(f"fun returned shape {F.shape} for a population of shape "
                             f"{rows.shape}; expected {rows.shape[:1]}")
        out = np.full(k.shape, np.inf)
        out[keep] = F
        strategy.tell(out.reshape(X.shape[:-1]))
        if callback is not None and strategy.nit != last:
            last = strategy.nit
            callback(strategy.nit, strategy.best_f)
    return strategy
