"""Experiment 1 of the paper (Section IV.A): seven optimizers on the 23 benchmark functions.

For each (algorithm, function) pair the runs are advanced together by
``jerklib.optimizers.minimize_runs`` (one objective call per iteration for all runs) and
summarised as in Tables 4-6 (`PairResult`): mean and standard deviation of the final best
values, plus best, worst, median, every final value, the mean best-so-far curve and the wall
time. `run_experiment` runs every pair of a `BenchConfig` in a process pool, puts the paper's
printed Tables 4-6 beside our numbers and adds the statistics
(``jerklib.experiments.statistics``); `bench` also writes the files.

Choices where the paper is silent
---------------------------------
- Seeds: run ``r`` of algorithm ``a`` on function ``Fk`` is seeded with
  ``numpy.random.SeedSequence([seed, a, k, r])``, where ``a`` is the algorithm's index in
  ``ALGORITHM_ORDER`` (iwoa-pso = 0 ... hho = 6) and ``k`` the function number (1..23). The seeds
  do not depend on which algorithms or functions are selected, on the order of execution or on
  ``jobs``, so a subset reproduces the corresponding cells of the full experiment and
  ``jobs = 1`` and ``jobs = N`` give identical numbers (``jerklib.experiments.config``).
- F7's noise: one generator per (algorithm, function) pair,
  ``SeedSequence([seed, a, k], spawn_key=(7,))``, shared by the runs advanced together (rows are
  drawn in run order). F7's values therefore depend on ``runs``, and run ``r`` of a batch is not
  the same as a lone run with the same seed on F7 (it is on every other function).
- Std is the sample standard deviation (``ddof = 1``, MATLAB's ``std``), the paper's
  environment.
- Statistics: see ``jerklib.experiments.statistics``.
- Worker processes end when the process that started them ends (killed included): each polls
  its parent's pid (`worker_pool`), so no orphan keeps computing.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Protocol

import numpy as np
import scipy

from jerklib import resources
from jerklib.errors import InputError
from jerklib.experiments import functions as registry
from jerklib.experiments import tables
from jerklib.experiments.config import (
    BenchConfig,
    curve_iterations,
    noise_seed,
    pair_bytes,
    run_seeds,
    validate,
)
from jerklib.experiments.results import ExperimentResult, PairResult, attach_paper
from jerklib.experiments.statistics import experiment_statistics

__all__ = ["Progress", "bench", "run_experiment", "run_pair", "run_pairs", "worker_pool"]

PARENT_POLL_S = 1.0
"""How often a worker checks that its parent is alive, seconds."""


class Progress(Protocol):
    """What `run_experiment` reports to: ``step(what)`` after each finished pair."""

    def step(self, what: str = "") -> None: ...


def run_pair(algorithm: str, function: str, runs: int = 20, iters: int = 500, pop: int = 30,
             seed: int = 0) -> PairResult:
    """Run one algorithm on one function `runs` times (vectorised over the runs).

    Parameters
    ----------
    algorithm : str
        Registry name.
    function : str
        ``"F1"`` .. ``"F23"``.
    runs, iters, pop, seed : int
        See `BenchConfig`.

    Returns
    -------
    PairResult
        Without the paper's cells (`attach_paper`).
    """
    from jerklib.optimizers import minimize_runs

    noise = np.random.default_rng(noise_seed(seed, algorithm, function))
    f = registry.get(function, rng=noise)
    t0 = time.perf_counter()
    results = minimize_runs(f, f.lower, f.upper, algorithm=algorithm, pop=pop, iters=iters,
                            seeds=run_seeds(seed, algorithm, function, runs))
    wall = time.perf_counter() - t0
    finals = np.array([r.fun for r in results], dtype=float)
    history = np.stack([np.asarray(r.history, dtype=float) for r in results])  # (runs, iters)
    keep = np.array(curve_iterations(history.shape[1])) - 1
    return PairResult(
        algorithm=algorithm, function=function,
        mean=float(np.mean(finals)), std=float(np.std(finals, ddof=1)),
        best=float(np.min(finals)), worst=float(np.max(finals)),
        median=float(np.median(finals)), finals=tuple(finals.tolist()),
        curve=tuple(history[:, keep].mean(axis=0).tolist()), nfev=int(results[0].nfev),
        wall_s=wall,
    )


def _run_task(task: tuple) -> PairResult:
    return run_pair(*task)


def _tasks(config: BenchConfig) -> list[tuple]:
    tasks = [(a, f, config.runs, config.iters, config.pop, config.seed)
             for a in config.algorithms for f in config.functions]
    # expensive pairs (30 variables) first, for load balancing; results are re-ordered later
    return sorted(tasks, key=lambda t: -registry.get(t[1]).dim)


def _exit_with_parent(interval: float = PARENT_POLL_S) -> None:
    """Pool initializer: end this worker as soon as its parent process is gone.

    A daemon thread compares ``os.getppid()`` with the parent seen at start-up; an orphan is
    re-parented (to init or a subreaper), so a change means the parent died, however it died.
    """
    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(interval)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def worker_pool(max_workers: int) -> ProcessPoolExecutor:
    """A process pool whose workers end with the process that created it (see
    `_exit_with_parent`)."""
    return ProcessPoolExecutor(max_workers=max_workers, initializer=_exit_with_parent)


def run_pairs(config: BenchConfig, jobs: int | None = None,
              progress: Progress | None = None) -> tuple[PairResult, ...]:
    """Run every (algorithm, function) pair of `config`.

    Parameters
    ----------
    config : BenchConfig
    jobs : int, optional
        Worker processes (default ``os.cpu_count()``); 1 runs in this process. The results do
        not depend on it.
    progress : Progress, optional
        Told about each finished pair.

    Returns
    -------
    tuple of PairResult
        In the order algorithms x functions of `config`, without the paper's cells.
    """
    validate(config)
    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"jobs = {jobs!r}; expected an integer jobs >= 1")
    tasks = _tasks(config)
    workers = 1 if jobs == 1 else min(jobs, len(tasks))
    resources.check_memory(workers * pair_bytes(config),
                           f"jobs = {workers} pairs at once, each of runs = {config.runs} x "
                           f"pop = {config.pop} over iters = {config.iters}")
    out: dict[tuple[str, str], PairResult] = {}
    if jobs == 1 or len(tasks) == 1:
        for t in tasks:
            out[(t[0], t[1])] = _run_task(t)
            if progress:
                progress.step(f"{t[0]} {t[1]}")
    else:
        pool = worker_pool(min(jobs, len(tasks)))
        try:
            futures = {pool.submit(_run_task, t): t for t in tasks}
            for fut in as_completed(futures):
                t = futures[fut]
                out[(t[0], t[1])] = fut.result()
                if progress:
                    progress.step(f"{t[0]} {t[1]}")
        except BaseException:
            pool.shutdown(wait=True, cancel_futures=True)  # do not finish the queued pairs
            raise
        pool.shutdown(wait=True)
    return tuple(out[(a, f)] for a in config.algorithms for f in config.functions)


def run_experiment(config: BenchConfig, jobs: int | None = None,
                   progress: Progress | None = None, paper: dict | None = None,
                   meta: Mapping | None = None) -> ExperimentResult:
    """Run every pair of `config`, beside the paper's cells, with the statistics.

    Parameters
    ----------
    config : BenchConfig
    jobs : int, optional
        Worker processes (default ``os.cpu_count()``); the results do not depend on it.
    progress : Progress, optional
    paper : dict, optional
        The paper's tables (default ``tables.load_paper_tables()``).
    meta : mapping, optional
        Added to the result's ``meta`` (e.g. the command line, the code's commit).

    Returns
    -------
    ExperimentResult
    """
    paper = tables.load_paper_tables() if paper is None else paper
    t0 = time.perf_counter()
    records = attach_paper(run_pairs(config, jobs=jobs, progress=progress), paper)
    wall = time.perf_counter() - t0
    info = {"wall_s": round(wall, 3), "jobs": jobs or os.cpu_count(),
            "cpu_count": os.cpu_count(), "numpy": np.__version__, "scipy": scipy.__version__}
    return ExperimentResult(config=config, records=records,
                            statistics=experiment_statistics(records, paper),
                            meta={**info, **(meta or {})})


def bench(config: BenchConfig, out: str | os.PathLike, jobs: int | None = None,
          progress: Progress | None = None, meta: Mapping | None = None) -> ExperimentResult:
    """Run the experiment and write ``bench.json``, ``bench.csv`` and ``tables.md`` to `out`.

    The configuration and `out` are checked first; nothing is written before every result is
    computed and rendered; the files replace the folder's content as one set
    (``ExperimentResult.write``).

    Returns
    -------
    ExperimentResult
    """
    from jerklib.outputs.files import check_output_folder

    validate(config)
    check_output_folder(out)
    paper = tables.load_paper_tables()
    result = run_experiment(config, jobs=jobs, progress=progress, paper=paper, meta=meta)
    result.write(out, paper)
    return result
