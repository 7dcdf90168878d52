"""All seven optimizers on one case's trajectory problem, over many seeds, against the exact
optimum (``jerklib compare``).

Each algorithm runs ``runs`` seeds (0..runs-1 offset by the case's seed) at the case's
population and iteration count, vectorized across runs (``jerklib.optimizers.minimize_runs``).
A run is *feasible* when its best point satisfies every limit as found, before the time-scaling
repair that ``jerklib plan`` applies.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from jerklib.baselines.spline_family import reference_optimum
from jerklib.baselines.summary import BaselineSummary
from jerklib.case import Case
from jerklib.errors import InputError
from jerklib.evaluation import feasibility
from jerklib.experiments.config import check_names
from jerklib.objective import TimeJerkObjective
from jerklib.optimizers import ALGORITHMS, minimize_runs

__all__ = ["CompareRecord", "CompareResult", "compare"]


@dataclass(frozen=True)
class CompareRecord:
    """The runs of one algorithm on the case.

    Attributes
    ----------
    algorithm : str
    mean, std, best, worst, median : float
        Of the final objective values (``std`` with ``ddof = 1``, 0 for one run).
    gap_mean_percent, gap_best_percent : float
        Mean and smallest gap to the exact optimum, percent of it.
    within_0_5_percent : int
        Runs within 0.5 % of the exact optimum.
    feasible_fraction : float
        Fraction of the runs whose best point meets every limit as found.
    wall_time_s : float
        Wall time of all runs, seconds.
    final : tuple of float, length runs
        Objective value of each run.
    total_time : tuple of float, length runs
        Total time T of each run's best point, seconds.
    """

    algorithm: str
    mean: float
    std: float
    best: float
    worst: float
    median: float
    gap_mean_percent: float
    gap_best_percent: float
    within_0_5_percent: int
    feasible_fraction: float
    wall_time_s: float
    final: tuple[float, ...]
    total_time: tuple[float, ...]

    def to_dict(self) -> dict:
        """The record of ``compare.json`` (lists for the per-run tuples)."""
        d = dataclasses.asdict(self)
        d["final"], d["total_time"] = list(self.final), list(self.total_time)
        return d


@dataclass(frozen=True)
class CompareResult:
    """The comparison of optimizers on a case.

    Attributes
    ----------
    case : str
        The case's name.
    reference_optimum : BaselineSummary
        The exact optimum of Eq. (1) (``jerklib.baselines.reference_optimum``).
    runs, population, iterations : int
    seeds : tuple of int
        The seed of each run (the same for every algorithm).
    records : tuple of CompareRecord
        One per algorithm, in the order asked for.
    """

    case: str
    reference_optimum: BaselineSummary
    runs: int
    population: int
    iterations: int
    seeds: tuple[int, ...]
    records: tuple[CompareRecord, ...]

    def to_dict(self) -> dict:
        """The ``compare.json`` document; the records are under ``"algorithms"``."""
        return {"case": self.case, "reference_optimum": self.reference_optimum.to_dict(),
                "runs": self.runs, "population": self.population,
                "iterations": self.iterations, "seeds": list(self.seeds),
                "algorithms": [r.to_dict() for r in self.records]}

    def __getitem__(self, key: str):
        """``result[key]`` = ``result.to_dict()[key]``, for callers written against the former
        dict result (notebook 06, ``tests/test_planning.py``); prefer the attributes."""
        return self.to_dict()[key]


def compare(case: Case, runs: int = 20, algorithms: Sequence[str] | None = None,
            reference: BaselineSummary | None = None) -> CompareResult:
    """Compare optimizers on ``case``.

    Parameters
    ----------
    case : Case
    runs : int
        Seeds per algorithm, >= 1.
    algorithms : sequence of str, optional
        Distinct names from ``jerklib.optimizers.ALGORITHMS`` (default: all of them).
    reference : BaselineSummary, optional
        The exact optimum, if already computed (``jerklib.baselines.reference_optimum``).

    Returns
    -------
    CompareResult
    """
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 1:
        raise InputError(f"runs must be a positive integer, got {runs!r}")
    names = list(ALGORITHMS) if algorithms is None else list(algorithms)
    check_names("algorithms", names, list(ALGORITHMS))
    ref = reference_optimum(case) if reference is None else reference
    f_ref = ref.objective
    obj = TimeJerkObjective(case)
    opt = case.optimizer
    seeds = [opt.seed + r for r in range(runs)]
    records = []
    for name in names:
        t0 = time.perf_counter()
        results = minimize_runs(obj, obj.lower, obj.upper, algorithm=name, pop=opt.population,
                                iters=opt.iterations, seeds=seeds, **opt.algorithm_params(name))
        wall = time.perf_counter() - t0
        X = np.array([r.x for r in results])
        F = np.array([r.fun for r in results])
        ok, _ = feasibility(obj.interpolator.metrics(X), case)
        gaps = 100 * (F - f_ref) / abs(f_ref)
        records.append(CompareRecord(
            algorithm=name,
            mean=float(F.mean()),
            std=float(F.std(ddof=1)) if runs > 1 else 0.0,
            best=float(F.min()),
            worst=float(F.max()),
            median=float(np.median(F)),
            gap_mean_percent=float(gaps.mean()),
            gap_best_percent=float(gaps.min()),
            within_0_5_percent=int((gaps <= 0.5).sum()),
            feasible_fraction=float(ok.mean()),
            wall_time_s=wall,
            final=tuple(F.tolist()),
            total_time=tuple(X.sum(axis=1).tolist()),
        ))
    return CompareResult(case=case.name, reference_optimum=ref, runs=runs,
                         population=opt.population, iterations=opt.iterations,
                         seeds=tuple(seeds), records=tuple(records))
