"""All seven optimizers on one case's trajectory problem, over many seeds, against the exact
optimum (``jerklib compare``).

Each algorithm runs ``runs`` seeds (0..runs-1 offset by the case's seed) at the case's
population and iteration count, vectorized across runs (``jerklib.optimizers.minimize_runs``).
A run is *feasible* when its best point satisfies every limit as found, before the time-scaling
repair that ``jerklib plan`` applies.
"""

from __future__ import annotations

import time

import numpy as np

from jerklib.baselines.spline_family import reference_optimum
from jerklib.case import Case
from jerklib.evaluation import feasibility
from jerklib.objective import TimeJerkObjective
from jerklib.optimizers import ALGORITHMS, minimize_runs

__all__ = ["compare"]


def compare(case: Case, runs: int = 20, algorithms=None, reference: dict | None = None) -> dict:
    """Compare optimizers on ``case``.

    Returns
    -------
    dict
        ``reference_optimum`` (as ``jerklib.baselines.reference_optimum``), ``runs``,
        ``population``, ``iterations`` and ``algorithms``: a list of records with ``algorithm``,
        ``mean``, ``std``, ``best``, ``worst``, ``median``, ``gap_mean_percent``,
        ``gap_best_percent``, ``within_0_5_percent`` (count), ``feasible_fraction``,
        ``wall_time_s``, ``final`` (objective per run), ``total_time`` (T per run).
    """
    if runs < 1:
        raise ValueError(f"--runs must be a positive integer, got {runs}")
    names = list(ALGORITHMS) if algorithms is None else list(algorithms)
    for name in names:
        if name not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {name!r}; valid: {', '.join(ALGORITHMS)}")
    ref = reference or reference_optimum(case)
    f_ref = ref["objective"]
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
        records.append({
            "algorithm": name,
            "mean": float(F.mean()),
            "std": float(F.std(ddof=1)) if runs > 1 else 0.0,
            "best": float(F.min()),
            "worst": float(F.max()),
            "median": float(np.median(F)),
            "gap_mean_percent": float(gaps.mean()),
            "gap_best_percent": float(gaps.min()),
            "within_0_5_percent": int((gaps <= 0.5).sum()),
            "feasible_fraction": float(ok.mean()),
            "wall_time_s": wall,
            "final": F.tolist(),
            "total_time": X.sum(axis=1).tolist(),
        })
    return {"case": case.name, "reference_optimum": ref, "runs": runs,
            "population": opt.population, "iterations": opt.iterations, "seeds": seeds,
            "algorithms": records}
