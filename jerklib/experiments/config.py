"""What Experiment 1 runs: `BenchConfig`, the algorithms' order and the seeding contract.

The seeding contract (see ``jerklib.experiments.runner`` for the reasons):

- run ``r`` of algorithm ``a`` on function ``Fk`` is seeded with
  ``numpy.random.SeedSequence([seed, a, k, r])``, where ``a`` is the algorithm's index in
  `ALGORITHM_ORDER` (iwoa-pso = 0 ... hho = 6) and ``k`` the function number (1..23);
- F7's noise: one generator per (algorithm, function) pair,
  ``SeedSequence([seed, a, k], spawn_key=(7,))``.

This module is below `results` and `runner` (both need the configuration), so that reading a
``bench.json`` does not import the code that runs the experiment.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from jerklib import resources
from jerklib.errors import InputError
from jerklib.experiments import functions as registry

__all__ = [
    "ALGORITHM_ORDER", "CURVE_POINTS", "SEEDING", "BenchConfig", "algorithm_index",
    "check_names", "curve_iterations", "function_index", "noise_seed", "pair_bytes", "run_seeds",
    "validate",
]

ALGORITHM_ORDER = ("iwoa-pso", "iwoa", "woa", "pso", "gwo", "mpa", "hho")
"""The paper's seven algorithms, in the column order of Tables 4-6 (also the seed index)."""
CURVE_POINTS = 60
SEEDING = ("run r of algorithm a on function Fk: SeedSequence([seed, a, k, r]), a = index in "
           + ", ".join(ALGORITHM_ORDER) + " (0-based), k = 1..23; F7 noise: "
           "SeedSequence([seed, a, k], spawn_key=(7,))")
"""The seeding contract as written into ``bench.json``."""


@dataclass(frozen=True)
class BenchConfig:
    """What to run.

    Attributes
    ----------
    algorithms : tuple of str
        Registry names (``jerklib.optimizers.ALGORITHMS``).
    functions : tuple of str
        ``"F1"`` .. ``"F23"``.
    runs, iters, pop : int
        Independent runs per pair, iterations per run, population size.
    seed : int
        Root seed (see the module docstring for the derivation).
    """

    algorithms: tuple[str, ...] = ALGORITHM_ORDER
    functions: tuple[str, ...] = registry.NAMES
    runs: int = 20
    iters: int = 500
    pop: int = 30
    seed: int = 0

    @classmethod
    def from_dict(cls, d: Mapping) -> BenchConfig:
        """The configuration of a ``bench.json`` document's ``"config"`` entry."""
        try:
            return cls(algorithms=tuple(d["algorithms"]), functions=tuple(d["functions"]),
                       runs=d["runs"], iters=d["iters"], pop=d["pop"], seed=d["seed"])
        except KeyError as exc:
            raise InputError(f"config has no {exc.args[0]!r} entry") from None


def check_names(field: str, values: Sequence[str], valid: Sequence[str]) -> None:
    """Raise `InputError` (one line, naming `field`) unless `values` is a non-empty list of
    distinct names from `valid`, each spelled exactly (case-sensitive: ``woa``, ``F1``)."""
    if isinstance(values, str):
        raise InputError(f"{field} must be a sequence of names, got the string {values!r}")
    values = list(values)
    if not values:
        raise InputError(f"{field} is empty; valid: {', '.join(valid)}")
    bad = [v for v in values if v not in valid]
    if bad:
        raise InputError(
            f"{field} has unknown name(s) {', '.join(map(str, bad))}; valid: {', '.join(valid)}"
        )
    twice = list(dict.fromkeys(v for v in values if values.count(v) > 1))
    if twice:
        raise InputError(f"{field} lists {', '.join(twice)} more than once")


def validate(config: BenchConfig) -> None:
    """Raise `InputError` (one line, naming the field) for a bad configuration: names, sizes
    within the caps of ``jerklib.resources`` and the memory of one pair (`pair_bytes`)."""
    from jerklib.optimizers import ALGORITHMS

    check_names("algorithms", config.algorithms, list(ALGORITHMS))
    check_names("functions", config.functions, registry.NAMES)
    for name, low, why, cap in (("runs", 2, " (for a standard deviation)", "MAX_RUNS"),
                                ("iters", 1, "", "MAX_ITERATIONS"),
                                ("pop", 2, "", "MAX_POPULATION"), ("seed", 0, "", "MAX_SEED")):
        value = getattr(config, name)
        if not isinstance(value, int | np.integer) or isinstance(value, bool) or value < low:
            expected = "a non-negative integer" if low == 0 else \
                f"an integer {name} >= {low}{why}"
            raise InputError(f"{name} = {value!r}; expected {expected}")
        resources.check_count(name, int(value), cap)
    dim = max(registry.get(f).dim for f in config.functions)
    resources.check_memory(pair_bytes(config), f"runs = {config.runs} x pop = {config.pop} x "
                                               f"{dim} variables over iters = {config.iters}")


def pair_bytes(config: BenchConfig) -> int:
    """Estimated memory of one (algorithm, function) pair of `config`, bytes: the runs' state
    and history (``jerklib.resources.optimizer_bytes``) plus the stacked (runs, iters) history
    and its copy sent back from a worker."""
    dim = max(registry.get(f).dim for f in config.functions)
    return (resources.optimizer_bytes(config.runs, config.pop, dim, config.iters)
            + 2 * 8 * config.runs * config.iters)


def algorithm_index(name: str) -> int:
    """Seed index of an algorithm: its position in `ALGORITHM_ORDER` (extras follow)."""
    if name in ALGORITHM_ORDER:
        return ALGORITHM_ORDER.index(name)
    from jerklib.optimizers import ALGORITHMS

    extras = [a for a in ALGORITHMS if a not in ALGORITHM_ORDER]
    return len(ALGORITHM_ORDER) + extras.index(name)


def function_index(name: str) -> int:
    """Seed index of a benchmark function: its number (F7 -> 7)."""
    return registry.NAMES.index(name) + 1


def run_seeds(seed: int, algorithm: str, function: str, runs: int) -> list[np.random.SeedSequence]:
    """The per-run seeds ``SeedSequence([seed, a, k, r])``, r = 0 .. runs-1."""
    a, k = algorithm_index(algorithm), function_index(function)
    return [np.random.SeedSequence([seed, a, k, r]) for r in range(runs)]


def noise_seed(seed: int, algorithm: str, function: str) -> np.random.SeedSequence:
    """The seed of F7's noise generator of a pair, ``SeedSequence([seed, a, k], spawn_key=(7,))``
    (shared by the runs advanced together)."""
    a, k = algorithm_index(algorithm), function_index(function)
    return np.random.SeedSequence([seed, a, k], spawn_key=(7,))


def curve_iterations(iters: int, points: int = CURVE_POINTS) -> list[int]:
    """Iterations (1-based) at which the mean convergence curve is kept: log-spaced, with 1 and
    ``iters``; at most `points` of them."""
    idx = np.unique(np.round(np.geomspace(1, iters, min(points, iters))).astype(int))
    return [int(i) for i in idx]
