"""Experiment 1 of the paper (Section IV.A) and the larger suites after it, as tasks.

The unit of work is a task (`Task`): one block of runs of one algorithm (with one setting of a
sweep) on one function. ``jerklib.optimizers.minimize_runs`` advances a block's runs together
(one objective call per iteration for all of them). `run_pairs` runs every task of a
`BenchConfig` in a local process pool, in this process (``jobs = 1``) or on a
``dask.distributed`` cluster (``client``), keeps each finished task on disk (`TaskStore`) so that
a rerun does not redo it, and joins the blocks of each (variant, algorithm, function) into a
`PairResult`: mean and standard deviation of the final best values as in Tables 4-6, plus best,
worst, median, every final value, the mean best-so-far curve, the evaluations per run and the
wall time. `run_experiment` adds the paper's printed Tables 4-6 and the statistics
(``jerklib.experiments.statistics``); `bench` also writes the files.

Choices where the paper is silent
---------------------------------
- Seeds (``jerklib.experiments.config``): run ``r`` of algorithm ``a`` on ``Fk`` is seeded with
  ``numpy.random.SeedSequence([seed, a, k, r])`` and F7's noise of that run with
  ``SeedSequence([seed, a, k, r], spawn_key=(7,))``. Nothing else enters, so a run's numbers do
  not depend on the selection of algorithms or functions, on the order of execution, on
  ``jobs``, on the block size, on the executor or on the number of workers: records are
  identical (their ``wall_s`` aside).
- Std is the sample standard deviation (``ddof = 1``, MATLAB's ``std``), the paper's
  environment.
- Statistics: see ``jerklib.experiments.statistics``.
- Bundles (`bundles`): small tasks that differ only in their function, of one dimension, run
  as one batch of runs with a box per run: their cost is mostly per call (per ask), not per
  run. The records are the same as task by task.
- Worker processes of the local pool (``concurrent.futures.ProcessPoolExecutor``) end when the
  process that started them ends, killed included: each polls its parent's pid.
- Task files (`TaskStore`): one ``.npz`` per finished task, named by a hash of the task and of
  the source of the code its numbers depend on (``jerklib/optimizers``, the benchmark
  functions, the seeding), written atomically; a changed algorithm therefore never reuses an
  old result.
"""

import contextlib
import dataclasses
import hashlib
import itertools
import json
import os
import signal
import threading
import time
from collections.abc import Iterator, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy

from jerklib import input_caps
from jerklib.experiments import config as cfg
from jerklib.experiments import functions as registry
from jerklib.experiments import tables
from jerklib.experiments.config import BenchConfig
from jerklib.experiments.results import ExperimentResult, PairResult, attach_paper, summary
from jerklib.experiments.statistics import experiment_statistics
from jerklib.memory import keep_freed_memory

__all__ = ["BlockResult", "Task", "TaskStore", "bench", "bundles", "run_block", "run_experiment",
           "run_pairs", "tasks"]


@dataclass(frozen=True)
class Task:
    """Runs ``first .. last - 1`` of one algorithm, with one sweep setting, on one function.

    Attributes
    ----------
    algorithm, function : str
    variant : tuple of (str, float or int)
        The sweep's settings for this algorithm (parameters, and ``pop`` if swept).
    first, last : int
        The block of runs.
    iters, pop, seed : int
        As in `BenchConfig` (``pop`` already taken from the variant when swept).
    dim : int or None
        Variables of a scalable function (None: its own).
    budget : str
        ``"iterations"`` or ``"evaluations"``.
    """

    algorithm: str
    function: str
    variant: tuple
    first: int
    last: int
    iters: int
    pop: int
    seed: int
    dim: int | None
    budget: str

    def describe(self) -> str:
        extra = "".join(f" {k}={v:g}" for k, v in self.variant)
        return f"{self.algorithm}{extra} {self.function} runs {self.first}-{self.last - 1}"


@dataclass(frozen=True)
class BlockResult:
    """The outcome of a `Task`.

    Attributes
    ----------
    finals : ndarray, shape (B,)
        Final best value of each run of the block.
    curves : ndarray, shape (B, K)
        Best-so-far values at ``curve_iterations(iters)`` (K of them) per run.
    nfev : int
        Evaluations per run.
    wall_s : float
        Wall time of the block, seconds (a bundle's, shared equally by its tasks).
    """

    finals: np.ndarray
    curves: np.ndarray
    nfev: int
    wall_s: float


def _objective(task: Task):
    """The benchmark function of a task; F7 draws each run's noise from its own generator."""
    f = registry.get(task.function, dim=task.dim)
    if not f.noisy:
        return f
    gens = [np.random.default_rng(s) for s in cfg.run_seeds(
        task.seed, task.algorithm, task.function, range(task.first, task.last), (7,))]
    noise = [np.empty((len(gens), 0))]  # noise[0][r, k]: the k-th number of run r's generator

    def noisy(X, run, k):  # row j: evaluation k[j] of run run[j] (run r's rows in order)
        while (n := noise[0].shape[1]) <= k.max():  # grown by doubling
            noise[0] = np.hstack([noise[0], np.stack([g.random(n + 1) for g in gens])])
        return f.noiseless(X) + noise[0][run, k]

    noisy.lower, noisy.upper, noisy.numbered = f.lower, f.upper, True
    return noisy


def run_block(tasks: list[Task]) -> list[BlockResult]:
    """Run a bundle of tasks (the work a worker does): one task, or tasks that differ only in
    their function, all of one dimension, as one batch of runs with a box per run (`bundles`).
    A run's numbers do not depend on the bundle; its wall time is the bundle's shared equally.

    Returns
    -------
    list of BlockResult
        One per task, in order.
    """
    from jerklib.optimizers import minimize_runs

    t0, task, funs = time.perf_counter(), tasks[0], [_objective(t) for t in tasks]
    seeds = [s for t in tasks for s in cfg.run_seeds(t.seed, t.algorithm, t.function,
                                                     range(t.first, t.last))]
    B = task.last - task.first
    lower, upper = (np.repeat([getattr(f, b) for f in funs], B, axis=0) for b in ("lower", "upper"))
    results = minimize_runs(_stacked(funs, B), lower, upper, algorithm=task.algorithm,
                            pop=task.pop, iters=task.iters, budget=task.budget, seeds=seeds,
                            **{k: v for k, v in task.variant if k != "pop"})
    wall, out = (time.perf_counter() - t0) / len(tasks), []
    for j in range(len(tasks)):
        runs = results[j * B:(j + 1) * B]
        history = np.stack([np.asarray(r.history, dtype=float) for r in runs])  # (B, iters)
        keep = np.array(cfg.curve_iterations(history.shape[1])) - 1
        out.append(BlockResult(np.array([r.fun for r in runs], dtype=float), history[:, keep],
                               nfev=int(runs[0].nfev), wall_s=wall))
    return out


def _stacked(funs: list, B: int):
    """The objective of a bundle: the rows of run r go to ``funs[r // B]``."""

    def stacked(X, run, k):  # rows in run order
        out, cut = np.empty(len(X)), np.searchsorted(run, B * np.arange(len(funs) + 1))
        for j, (f, a, b) in enumerate(zip(funs, cut, cut[1:], strict=False)):
            if a < b:
                out[a:b] = f(X[a:b], run[a:b] - j * B, k[a:b]) if getattr(f, "numbered", 0) \
                    else f(X[a:b])
        return out

    stacked.numbered = True
    return stacked


# A task is small up to this many population values (runs x pop x dim): Experiment 1's on
# F14-F23; for HHO, whose cost is per ask, also those on F1-F13.
BUNDLE_VALUES = {"hho": 50_000, "other": 5_000}


def bundles(todo: list[Task]) -> list[list[Task]]:
    """`todo` as the bundles `run_block` takes, in order: a task alone, or the small tasks that
    differ only in their function, of one dimension (`BUNDLE_VALUES`)."""
    groups: dict = {}
    for t in todo:
        dim = registry.get(t.function, dim=t.dim).dim
        cap = BUNDLE_VALUES.get(t.algorithm, BUNDLE_VALUES["other"])
        small = (t.last - t.first) * t.pop * dim <= cap
        groups.setdefault((dataclasses.replace(t, function=""), dim) if small else t, []).append(t)
    return list(groups.values())


def _join(task: Task, blocks: list[BlockResult]) -> PairResult:
    finals = np.concatenate([b.finals for b in blocks])
    curves = np.concatenate([b.curves for b in blocks])
    return PairResult(algorithm=task.algorithm, function=task.function, **summary(finals),
                      finals=tuple(finals.tolist()), curve=tuple(curves.mean(axis=0).tolist()),
                      nfev=blocks[0].nfev, wall_s=float(sum(b.wall_s for b in blocks)),
                      variant=dict(task.variant), dim=registry.get(task.function, dim=task.dim).dim)


def tasks(config: BenchConfig) -> list[Task]:
    """Every task of `config`, in the order variants x algorithms x functions x blocks."""
    B = config.run_block
    return [Task(a, f, tuple(v.items()), first, min(first + B, config.runs), config.iters,
                 int(v.get("pop", config.pop)), config.seed, config.dim, config.budget)
            for a in config.algorithms for v in cfg.variants(config, a)
            for f in config.functions for first in range(0, config.runs, B)]


def code_version() -> str:
    """A hash of the source the numbers depend on (optimizers, functions, seeding, tasks)."""
    root, h = Path(__file__).resolve().parents[1], hashlib.sha256()
    for path in sorted([*(root / "optimizers").glob("*.py"), root / "experiments" / "functions.py",
                        root / "experiments" / "config.py", Path(__file__)]):
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:16]


class TaskStore:
    """Finished tasks on disk, one ``.npz`` per task: what makes a bench resumable.

    Parameters
    ----------
    folder : path
        Created when the first task is stored.
    """

    def __init__(self, folder: str | os.PathLike):
        self.folder, self.version = Path(folder), code_version()

    def path(self, task: Task) -> Path:
        text = json.dumps([self.version, *dataclasses.astuple(task)], default=str)
        return self.folder / (hashlib.sha256(text.encode()).hexdigest()[:32] + ".npz")

    def get(self, task: Task) -> BlockResult | None:
        """The stored result of `task`, or None (absent, or unreadable: then it is redone)."""
        try:
            with np.load(self.path(task)) as z:
                return BlockResult(finals=z["finals"], curves=z["curves"],
                                   nfev=int(z["nfev"]), wall_s=float(z["wall_s"]))
        except (OSError, KeyError, ValueError):
            return None

    def put(self, task: Task, result: BlockResult) -> None:
        """Store `result` atomically (a temporary file renamed into place)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        p = self.path(task)
        tmp = p.with_name(f".{p.stem}.{os.getpid()}.{threading.get_ident()}.tmp.npz")
        np.savez(tmp, **dataclasses.asdict(result))
        os.replace(tmp, p)


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _exit_with_parent() -> None:
    """Pool initializer: end this worker once the process that started it is gone (killed
    included; an orphan is re-parented, so its parent pid changes), so no orphan computes on.
    The parent alone handles Ctrl-C, and SIGTERM (how the parent stops its workers) ends a
    worker quietly, not through a handler inherited from the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)  # blocked by _computed's fork
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _computed(todo: list[list[Task]], jobs: int,
              client: Any) -> Iterator[tuple[Task, BlockResult]]:
    """``(task, result)`` as each bundle finishes: in this process (one job or one bundle), in
    a local process pool or on the cluster of `client`."""
    if not todo or (client is None and (jobs == 1 or len(todo) == 1)):
        yield from ((t, r) for b in todo for t, r in zip(b, run_block(b), strict=True))
        return
    if client is None:
        pool = ProcessPoolExecutor(min(jobs, len(todo)), initializer=_exit_with_parent)
    else:
        with contextlib.suppress(Exception):  # the CLI's allocator setting: a speed-up only
            client.run(keep_freed_memory)
        pool = client.get_executor(pure=False)
    try:
        # The pool forks at its first submit; a signal then could reach an at-fork hook, which
        # swallows the exception (the command would go on), so it waits for the workers.
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
        try:
            futures = {pool.submit(run_block, b): b for b in todo}
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        for fut in as_completed(futures):
            yield from zip(futures[fut], fut.result(), strict=True)
    except BaseException:  # interrupted: stop the running tasks too, not only the queued ones
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            process.terminate()
        if client is not None:
            pool.shutdown(wait=False)  # cancels the cluster's tasks
        raise
    finally:
        if client is None:
            pool.shutdown(wait=True, cancel_futures=True)


def run_pairs(config: BenchConfig, jobs: int | None = None, progress=None,
              client: Any = None, store: TaskStore | None = None,
              counts: dict | None = None) -> tuple[PairResult, ...]:
    """Run every task of `config` and join the blocks into one record per pair.

    Parameters
    ----------
    config : BenchConfig
    jobs : int, optional
        Local worker processes (default ``os.cpu_count()``); 1 runs in this process. Ignored
        with `client`. The results do not depend on it.
    progress : object with ``step(what: str)``, optional
        Told about each finished task (stored ones first), e.g. ``jerklib.cli.progress.Progress``.
    client : distributed.Client, optional
        Run the tasks on this ``dask.distributed`` cluster instead (its workers need jerklib).
    store : TaskStore, optional
        Tasks found there are not run again; each finished task is stored at once.
    counts : dict, optional
        Filled with ``tasks``, ``stored`` (found in `store`) and ``run``.

    Returns
    -------
    tuple of PairResult
        In the order algorithms x variants x functions, without the paper's cells.
    """
    cfg.validate(config)
    jobs = cfg.check_int("jobs", (os.cpu_count() or 1) if jobs is None else jobs, 1)
    todo = tasks(config)
    every = bundles(todo)
    workers = 1 if jobs == 1 or client is not None else min(jobs, len(every))
    most = max(map(len, every))
    input_caps.check_memory(workers * most * cfg.pair_bytes(config),
                           f"jobs = {workers} x {most} pair(s) at once (`bundles`), each of runs = "
                           f"{config.run_block} x pop = {config.pop} over iters = {config.iters}")
    stored = ((t, store.get(t)) for t in todo) if store is not None else ()
    done: dict[Task, BlockResult] = {t: r for t, r in stored if r is not None}
    for _ in done:
        if progress:
            progress.step("stored")
    left = [t for t in todo if t not in done]
    if counts is not None:
        counts.update(tasks=len(todo), stored=len(done), run=len(left))
    work = bundles(left)  # expensive ones (many tasks, many variables) first: load balancing
    work.sort(key=lambda b: -len(b) * registry.get(b[0].function, dim=b[0].dim).dim)
    for t, r in _computed(work, jobs, client):
        done[t] = r
        if store is not None:
            store.put(t, r)
        if progress:
            progress.step(t.describe())
    pairs = [list(ts) for _, ts in  # a pair's blocks are in a row
             itertools.groupby(todo, key=lambda t: (t.variant, t.algorithm, t.function))]
    return tuple(_join(ts[0], [done[t] for t in ts]) for ts in pairs)


def run_experiment(config: BenchConfig, jobs: int | None = None, progress=None,
                   paper: dict | None = None, meta: Mapping | None = None, client: Any = None,
                   store: TaskStore | None = None) -> ExperimentResult:
    """Run every pair of `config`, beside the paper's cells, with the statistics.

    Parameters
    ----------
    config : BenchConfig
    jobs : int, optional
        Worker processes (default ``os.cpu_count()``); the results do not depend on it.
    paper : dict, optional
        The paper's tables (default ``tables.load_paper_tables()``).
    meta : mapping, optional
        Added to the result's ``meta`` (e.g. the command line, the code's commit).
    progress, client, store
        See `run_pairs`.

    Returns
    -------
    ExperimentResult
    """
    paper = tables.load_paper_tables() if paper is None else paper
    t0 = time.perf_counter()
    counts: dict = {}
    records = attach_paper(run_pairs(config, jobs=jobs, progress=progress, client=client,
                                     store=store, counts=counts), paper)
    wall, executor = time.perf_counter() - t0, f"local process pool ({jobs or os.cpu_count()} jobs)"
    if client is not None:
        try:
            workers = len(client.scheduler_info().get("workers", {}))
        except Exception:  # noqa: BLE001 - only for the record
            workers = "?"
        executor = f"dask.distributed scheduler {client.scheduler.address} ({workers} workers)"
    info = {"wall_s": round(wall, 3), "executor": executor, "jobs": jobs or os.cpu_count(),
            "tasks": counts.get("tasks"), "tasks_stored": counts.get("stored"),
            "cpu_count": os.cpu_count(), "numpy": np.__version__, "scipy": scipy.__version__}
    statistics = experiment_statistics(records, paper if config.dim in (None, 30) else None)
    return ExperimentResult(config=config, records=records, statistics=statistics,
                            meta={**info, **(meta or {})})


def bench(config: BenchConfig, out: str | os.PathLike, jobs: int | None = None, progress=None,
          meta: Mapping | None = None, client: Any = None,
          store: TaskStore | None = None) -> ExperimentResult:
    """Run the experiment and write ``bench.json``, ``bench.csv`` and ``tables.md`` to `out`.

    `out` and the configuration are checked first; nothing is written before every result is
    computed and rendered; the files replace the folder's content as one set
    (``ExperimentResult.write``).

    Returns
    -------
    ExperimentResult
    """
    from jerklib.outputs.files import check_output_folder

    check_output_folder(out)
    result = run_experiment(config, jobs=jobs, progress=progress, meta=meta, client=client,
                            store=store)
    result.write(out)
    return result
