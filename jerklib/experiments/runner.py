"""Experiment 1 of the paper (Section IV.A): seven optimizers on the 23 benchmark functions.

For each (algorithm, function) pair the runs are advanced together by
``jerklib.optimizers.minimize_runs`` (one objective call per iteration for all runs) and
summarised as in Tables 4-6: mean and standard deviation of the final best values, plus best,
worst, median, every final value, the mean best-so-far curve and the wall time. Statistics: the
Wilcoxon rank-sum test (``scipy.stats.ranksums``) of IWOA-PSO against each peer per function, and
the Friedman test over the functions (``scipy.stats.friedmanchisquare``) with mean ranks
(``scipy.stats.rankdata``). The paper's printed Tables 4-6 (``jerklib/paper/paper_tables.csv``) are put
beside our numbers.

Choices where the paper is silent
---------------------------------
- Seeds: run ``r`` of algorithm ``a`` on function ``Fk`` is seeded with
  ``numpy.random.SeedSequence([seed, a, k, r])``, where ``a`` is the algorithm's index in
  ``ALGORITHM_ORDER`` (iwoa-pso = 0 ... hho = 6) and ``k`` the function number (1..23). The seeds
  do not depend on which algorithms or functions are selected, on the order of execution or on
  ``jobs``, so a subset reproduces the corresponding cells of the full experiment and
  ``jobs = 1`` and ``jobs = N`` give identical numbers.
- F7's noise: one generator per (algorithm, function) pair,
  ``SeedSequence([seed, a, k], spawn_key=(7,))``, shared by the runs advanced together (rows are
  drawn in run order). F7's values therefore depend on ``runs``, and run ``r`` of a batch is not
  the same as a lone run with the same seed on F7 (it is on every other function).
- Std is the sample standard deviation (``ddof = 1``, MATLAB's ``std``), the paper's
  environment.
- Friedman mean ranks: per function the algorithms' mean final values are ranked
  (``rankdata``, ties averaged) after rounding to 10 significant digits, so that differences at
  round-off level (e.g. all algorithms at -1.0316284535 on F16) count as ties.
- Wilcoxon outcome: ``"+"`` when IWOA-PSO is significantly better (p < 0.05 and its rank sum is
  the smaller), ``"-"`` when significantly worse, ``"="`` otherwise.
"""

from __future__ import annotations

import csv
import io
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from jerklib.experiments import functions as registry

ALGORITHM_ORDER = ("iwoa-pso", "iwoa", "woa", "pso", "gwo", "mpa", "hho")
"""The paper's seven algorithms, in the column order of Tables 4-6 (also the seed index)."""

LABELS = {"iwoa-pso": "IWOA-PSO", "iwoa": "IWOA", "woa": "WOA", "pso": "PSO", "gwo": "GWO",
          "mpa": "MPA", "hho": "HHO"}
REFERENCE = "iwoa-pso"
ALPHA = 0.05
PAPER_TABLES = Path(__file__).resolve().parent.parent / "paper" / "paper_tables.csv"
TABLES = (
    ("Table 4", "unimodal functions", registry.NAMES[0:7]),
    ("Table 5", "multimodal functions", registry.NAMES[7:13]),
    ("Table 6", "fixed-dimension multimodal functions", registry.NAMES[13:23]),
)
CURVE_POINTS = 60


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


@dataclass
class PairResult:
    """Summary of the runs of one algorithm on one function.

    Attributes
    ----------
    algorithm, function : str
    mean, std, best, worst, median : float
        Of the final best values (``std`` with ``ddof = 1``).
    finals : list of float, length runs
        Final best value of every run, in run order.
    curve : list of float, length len(curve_iters)
        Mean over the runs of the best-so-far value at the iterations ``curve_iters``.
    nfev : int
        Objective evaluations per run.
    wall_s : float
        Wall time of the pair (all runs), seconds.
    """

    algorithm: str
    function: str
    mean: float
    std: float
    best: float
    worst: float
    median: float
    finals: list[float]
    curve: list[float]
    nfev: int
    wall_s: float
    paper: dict = field(default_factory=dict)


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


def curve_iterations(iters: int, points: int = CURVE_POINTS) -> list[int]:
    """Iterations (1-based) at which the mean convergence curve is kept: log-spaced, with 1 and
    ``iters``; at most `points` of them."""
    idx = np.unique(np.round(np.geomspace(1, iters, min(points, iters))).astype(int))
    return [int(i) for i in idx]


def validate(config: BenchConfig) -> None:
    """Raise ``ValueError`` (one line, listing valid names) for a bad configuration."""
    from jerklib.optimizers import ALGORITHMS

    if not config.algorithms:
        raise ValueError("no algorithms selected")
    if not config.functions:
        raise ValueError("no functions selected")
    bad = [a for a in config.algorithms if a not in ALGORITHMS]
    if bad:
        raise ValueError(
            f"unknown algorithm(s) {', '.join(bad)}; valid: {', '.join(ALGORITHMS)}"
        )
    bad = [f for f in config.functions if f not in registry.NAMES]
    if bad:
        raise ValueError(
            f"unknown function(s) {', '.join(bad)}; valid: {', '.join(registry.NAMES)}"
        )
    for name in ("algorithms", "functions"):
        values = getattr(config, name)
        if len(set(values)) != len(values):
            raise ValueError(f"{name} lists a name twice: {', '.join(values)}")
    if config.runs < 2:
        raise ValueError(f"runs = {config.runs}; expected runs >= 2 (for a standard deviation)")
    if config.iters < 1:
        raise ValueError(f"iters = {config.iters}; expected iters >= 1")
    if config.pop < 2:
        raise ValueError(f"pop = {config.pop}; expected pop >= 2")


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
    """
    from jerklib.optimizers import minimize_runs

    a, k = algorithm_index(algorithm), function_index(function)
    noise = np.random.default_rng(np.random.SeedSequence([seed, a, k], spawn_key=(7,)))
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
        median=float(np.median(finals)), finals=finals.tolist(),
        curve=history[:, keep].mean(axis=0).tolist(), nfev=int(results[0].nfev),
        wall_s=wall,
    )


def _run_task(task: tuple) -> PairResult:
    return run_pair(*task)


def _tasks(config: BenchConfig) -> list[tuple]:
    tasks = [(a, f, config.runs, config.iters, config.pop, config.seed)
             for a in config.algorithms for f in config.functions]
    # expensive pairs (30 variables) first, for load balancing; results are re-ordered later
    return sorted(tasks, key=lambda t: -registry.get(t[1]).dim)


class Progress:
    """A hand-written progress bar on a stream (stderr); only a final line when not a TTY."""

    def __init__(self, total: int, stream=None, label: str = "bench"):
        self.total, self.done, self.label = total, 0, label
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.t0 = time.perf_counter()

    def step(self, what: str = "") -> None:
        self.done += 1
        if self.tty:
            width = 30
            filled = int(width * self.done / self.total)
            elapsed = time.perf_counter() - self.t0
            eta = elapsed / self.done * (self.total - self.done)
            self.stream.write(
                f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                f"{self.done}/{self.total} {elapsed:6.1f} s, eta {eta:5.1f} s {what:<14}"
            )
            self.stream.flush()

    def close(self) -> float:
        elapsed = time.perf_counter() - self.t0
        if self.tty:
            self.stream.write("\n")
        self.stream.write(f"{self.label}: {self.done}/{self.total} pairs in {elapsed:.1f} s\n")
        self.stream.flush()
        return elapsed


def run_experiment(config: BenchConfig, jobs: int | None = None,
                   progress: Progress | None = None) -> list[PairResult]:
    """Run every (algorithm, function) pair of `config`.

    Parameters
    ----------
    config : BenchConfig
    jobs : int, optional
        Worker processes (default ``os.cpu_count()``); 1 runs in this process. The results do
        not depend on it.
    progress : Progress, optional

    Returns
    -------
    list of PairResult
        In the order algorithms x functions of `config`.
    """
    validate(config)
    jobs = (os.cpu_count() or 1) if jobs is None else int(jobs)
    if jobs < 1:
        raise ValueError(f"jobs = {jobs}; expected jobs >= 1")
    tasks = _tasks(config)
    out: dict[tuple[str, str], PairResult] = {}
    if jobs == 1 or len(tasks) == 1:
        for t in tasks:
            out[(t[0], t[1])] = _run_task(t)
            if progress:
                progress.step(f"{t[0]} {t[1]}")
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, len(tasks))) as pool:
            futures = {pool.submit(_run_task, t): t for t in tasks}
            for fut in as_completed(futures):
                t = futures[fut]
                out[(t[0], t[1])] = fut.result()
                if progress:
                    progress.step(f"{t[0]} {t[1]}")
    return [out[(a, f)] for a in config.algorithms for f in config.functions]


# ---------------------------------------------------------------------------------------------
# the paper's tables


def load_paper_tables(path: str | os.PathLike = PAPER_TABLES) -> dict[tuple[str, str, str], dict]:
    """Read ``jerklib/paper/paper_tables.csv``.

    Returns
    -------
    dict
        ``(function, statistic, algorithm) -> {"value": float, "printed": str, "flag": str,
        "note": str}`` with statistic ``"mean"`` or ``"std"``.
    """
    table = {}
    with open(path, newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            table[(row["function"], row["statistic"], row["algorithm"])] = {
                "value": float(row["value"]), "printed": row["printed"],
                "flag": row["flag"], "note": row["note"],
            }
    return table


def attach_paper(results: Sequence[PairResult], paper: dict) -> None:
    """Set ``result.paper`` = paper_mean, paper_std, paper_flag (and printed strings)."""
    for r in results:
        m = paper.get((r.function, "mean", r.algorithm))
        s = paper.get((r.function, "std", r.algorithm))
        if m is None or s is None:
            r.paper = {}
            continue
        flags = [x for x in (m["flag"], s["flag"]) if x]
        r.paper = {
            "paper_mean": m["value"], "paper_std": s["value"],
            "paper_mean_printed": m["printed"], "paper_std_printed": s["printed"],
            "paper_flag": "; ".join(
                f"{stat}: {fl}" for stat, fl in (("mean", m["flag"]), ("std", s["flag"])) if fl
            ) if flags else "",
        }


# ---------------------------------------------------------------------------------------------
# statistics


def _round_sig(x: float, digits: int = 10) -> float:
    if x == 0 or not math.isfinite(x):
        return x
    return round(x, digits - 1 - int(math.floor(math.log10(abs(x)))))


def mean_ranks(table: dict[str, dict[str, float]], algorithms: Sequence[str],
               functions: Sequence[str]) -> dict[str, float]:
    """Mean Friedman rank of each algorithm over `functions` (rank 1 = smallest mean).

    Parameters
    ----------
    table : dict
        ``table[algorithm][function]`` = mean final value.
    """
    M = np.array([[_round_sig(table[a][f]) for a in algorithms] for f in functions])
    R = stats.rankdata(M, axis=1)  # (functions, algorithms)
    return {a: float(r) for a, r in zip(algorithms, R.mean(axis=0), strict=True)}


def statistics(results: Sequence[PairResult], paper: dict | None = None) -> dict:
    """Wilcoxon rank-sum tests against the reference and the Friedman test.

    Returns
    -------
    dict
        ``{"alpha", "reference", "ranksums": [...], "wins": {...}, "friedman": {...}}``.
    """
    algorithms = list(dict.fromkeys(r.algorithm for r in results))
    functions = list(dict.fromkeys(r.function for r in results))
    by = {(r.algorithm, r.function): r for r in results}
    ref = REFERENCE if REFERENCE in algorithms else algorithms[0]
    rs, wins = [], {}
    for a in algorithms:
        if a == ref:
            continue
        count = {"+": 0, "=": 0, "-": 0}
        for f in functions:
            x, y = np.array(by[(ref, f)].finals), np.array(by[(a, f)].finals)
            res = stats.ranksums(x, y)
            p = float(res.pvalue)
            z = float(res.statistic)
            if not math.isfinite(p):  # identical constant samples
                p, z = 1.0, 0.0
            outcome = "=" if p >= ALPHA else ("+" if z < 0 else "-")
            count[outcome] += 1
            rs.append({"function": f, "algorithm": a, "statistic": z, "p_value": p,
                       "outcome": outcome})
        wins[a] = count
    means = {a: {f: by[(a, f)].mean for f in functions} for a in algorithms}
    fried: dict = {"functions": functions, "mean_ranks": mean_ranks(means, algorithms, functions)}
    if len(algorithms) >= 3 and len(functions) >= 2:
        M = np.array([[_round_sig(means[a][f]) for f in functions] for a in algorithms])
        res = stats.friedmanchisquare(*M)
        fried["statistic"] = float(res.statistic) if math.isfinite(res.statistic) else None
        fried["p_value"] = float(res.pvalue) if math.isfinite(res.pvalue) else None
    else:
        fried["statistic"] = fried["p_value"] = None
        fried["note"] = "the Friedman test needs at least 3 algorithms and 2 functions"
    if paper:
        have = [a for a in algorithms if all((f, "mean", a) in paper for f in functions)]
        if have:
            pm = {a: {f: paper[(f, "mean", a)]["value"] for f in functions} for a in have}
            fried["paper_mean_ranks"] = mean_ranks(pm, have, functions)
    return {"alpha": ALPHA, "reference": ref, "ranksums": rs, "wins": wins, "friedman": fried}


# ---------------------------------------------------------------------------------------------
# outputs


def _finite(x):
    """JSON-safe number: non-finite floats become None."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _clean(obj):
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    return _finite(obj)


def to_json(config: BenchConfig, results: Sequence[PairResult], stats_: dict,
            meta: dict) -> dict:
    """The ``bench.json`` document."""
    records = []
    for r in results:
        d = asdict(r)
        paper = d.pop("paper")
        d.update(paper)
        records.append(d)
    return _clean({
        "experiment": "Experiment 1 (Section IV.A, Tables 4-6)",
        "config": asdict(config),
        "seeding": "run r of algorithm a on function Fk: SeedSequence([seed, a, k, r]), a = "
                   "index in " + ", ".join(ALGORITHM_ORDER) + " (0-based), k = 1..23; F7 noise: "
                   "SeedSequence([seed, a, k], spawn_key=(7,))",
        "std_ddof": 1,
        "curve_iters": curve_iterations(config.iters),
        "meta": meta,
        "records": records,
        "statistics": stats_,
    })


CSV_FIELDS = ("algorithm", "function", "mean", "std", "best", "worst", "median", "paper_mean",
              "paper_std", "paper_flag", "ranksum_p", "ranksum_outcome", "nfev", "wall_s",
              "finals")


def to_csv(results: Sequence[PairResult], stats_: dict) -> str:
    """The ``bench.csv`` text: one row per pair; ``finals`` is space-separated."""
    p = {(d["algorithm"], d["function"]): d for d in stats_["ranksums"]}
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    for r in results:
        t = p.get((r.algorithm, r.function), {})
        w.writerow({
            "algorithm": r.algorithm, "function": r.function, "mean": repr(r.mean),
            "std": repr(r.std), "best": repr(r.best), "worst": repr(r.worst),
            "median": repr(r.median),
            "paper_mean": repr(r.paper["paper_mean"]) if r.paper else "",
            "paper_std": repr(r.paper["paper_std"]) if r.paper else "",
            "paper_flag": r.paper.get("paper_flag", ""),
            "ranksum_p": repr(t["p_value"]) if t else "",
            "ranksum_outcome": t.get("outcome", ""), "nfev": r.nfev,
            "wall_s": f"{r.wall_s:.3f}", "finals": " ".join(repr(v) for v in r.finals),
        })
    return buf.getvalue()


def _fmt(x: float | None, function: str) -> str:
    if x is None or not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    if function in registry.NAMES[13:]:
        return f"{x:.7g}"
    return f"{x:.3e}"


def to_markdown(config: BenchConfig, results: Sequence[PairResult], stats_: dict,
                paper: dict, command: str = "") -> str:
    """``tables.md``: our Tables 4-6 beside the paper's, Wilcoxon and Friedman summaries."""
    algorithms = list(dict.fromkeys(r.algorithm for r in results))
    functions = list(dict.fromkeys(r.function for r in results))
    by = {(r.algorithm, r.function): r for r in results}
    lines = [
        f"Runs: {config.runs} per pair, {config.iters} iterations, population {config.pop}, "
        f"seed {config.seed}. Std with ddof = 1. Each function has two rows per statistic: "
        "**ours** and the paper's printed value (⚠ = flagged in `jerklib/paper/paper_tables.csv`, "
        "see the notes below each table).",
        "",
    ]
    if command:
        lines[0:0] = [f"Command: `{command}`", ""]
    head = "| Function | Stat | Source | " + " | ".join(LABELS.get(a, a) for a in algorithms) + " |"
    sep = "|" + "---|" * (3 + len(algorithms))
    for title, what, names in TABLES:
        names = [f for f in names if f in functions]
        if not names:
            continue
        lines += [f"### {title}: {what}", "", head, sep]
        notes = []
        for f in names:
            opt = registry.get(f).optimum
            for stat in ("mean", "std"):
                ours = [_fmt(getattr(by[(a, f)], stat), f) for a in algorithms]
                label = f"{f} (min {opt:.6g})" if stat == "mean" else ""
                lines.append(f"| {label} | {stat.capitalize()} | ours | " + " | ".join(ours) + " |")
                cells = []
                for a in algorithms:
                    c = paper.get((f, stat, a))
                    if c is None:
                        cells.append("—")
                        continue
                    mark = ""
                    if c["flag"]:
                        notes.append(f"- {f} {stat} {LABELS.get(a, a)} `{c['printed']}`: "
                                     f"{c['flag']} — {c['note']}")
                        mark = f" ⚠{len(notes)}"
                    cells.append(f"{c['printed']}{mark}")
                lines.append("| | | paper | " + " | ".join(cells) + " |")
        lines.append("")
        if notes:
            lines += ["Flagged paper cells:", ""]
            lines += [f"{i}. {n[2:]}" for i, n in enumerate(notes, 1)]
            lines.append("")
    # Wilcoxon
    ref = stats_["reference"]
    peers = [a for a in algorithms if a != ref]
    if peers:
        lines += [
            f"### Wilcoxon rank-sum test, {LABELS.get(ref, ref)} against each peer",
            "",
            f"p-values of `scipy.stats.ranksums` on the {config.runs} final values; "
            f"+ / − : {LABELS.get(ref, ref)} significantly better / worse (p < {ALPHA}), "
            "= : no significant difference.",
            "",
            "| Function | " + " | ".join(LABELS.get(a, a) for a in peers) + " |",
            "|" + "---|" * (1 + len(peers)),
        ]
        p = {(d["function"], d["algorithm"]): d for d in stats_["ranksums"]}
        for f in functions:
            lines.append(f"| {f} | " + " | ".join(
                f"{p[(f, a)]['p_value']:.2e} {p[(f, a)]['outcome']}" for a in peers) + " |")
        w = stats_["wins"]
        lines.append("| +/=/− | " + " | ".join(
            f"{w[a]['+']}/{w[a]['=']}/{w[a]['-']}" for a in peers) + " |")
        lines.append("")
    fr = stats_["friedman"]
    lines += ["### Friedman mean ranks over the functions (1 = best)", ""]
    if fr.get("statistic") is not None:
        lines += [f"Friedman chi-square = {fr['statistic']:.3f}, p = {fr['p_value']:.2e} "
                  f"({len(functions)} functions, {len(algorithms)} algorithms).", ""]
    elif fr.get("note"):
        lines += [f"Friedman test: not computed ({fr['note']}).", ""]
    lines += ["| Source | " + " | ".join(LABELS.get(a, a) for a in algorithms) + " |",
              "|" + "---|" * (1 + len(algorithms)),
              "| ours | " + " | ".join(f"{fr['mean_ranks'][a]:.2f}" for a in algorithms) + " |"]
    if "paper_mean_ranks" in fr:
        pr = fr["paper_mean_ranks"]
        lines.append("| paper (printed means) | " + " | ".join(
            f"{pr[a]:.2f}" if a in pr else "—" for a in algorithms) + " |")
        lines += ["", "The paper's ranks use its printed means as read (flagged cells included, "
                  "extraction damage repaired as in `jerklib/paper/paper_tables.csv`)."]
    lines.append("")
    return "\n".join(lines)


def _scipy_version() -> str:
    import scipy

    return scipy.__version__


def _git_commit() -> str | None:
    """The checkout's commit (``-dirty``: local changes to the code the results depend on)."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "jerklib/optimizers",
                                "jerklib/benchmarks.py", "jerklib/experiment.py"], cwd=root,
                               capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "")


def bench(config: BenchConfig, out: str | os.PathLike, jobs: int | None = None,
          progress: Progress | None = None, command: str = "",
          write_text: Callable | None = None, write_json: Callable | None = None) -> dict:
    """Run the experiment and write ``bench.json``, ``bench.csv`` and ``tables.md`` to `out`.

    Nothing is written before every result is computed and rendered; each file is written
    atomically (``jerklib.outputs.files``).

    Returns
    -------
    dict
        The ``bench.json`` document.
    """
    from jerklib.outputs.files import write_json_atomic, write_text_atomic

    write_text = write_text or write_text_atomic
    write_json = write_json or write_json_atomic
    validate(config)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a directory")
    paper = load_paper_tables()
    t0 = time.perf_counter()
    results = run_experiment(config, jobs=jobs, progress=progress)
    wall = time.perf_counter() - t0
    attach_paper(results, paper)
    st = statistics(results, paper)
    meta = {"wall_s": round(wall, 3), "jobs": jobs or os.cpu_count(), "command": command,
            "cpu_count": os.cpu_count(), "numpy": np.__version__,
            "scipy": _scipy_version(), "git_commit": _git_commit()}
    doc = to_json(config, results, st, meta)
    csv_text = to_csv(results, st)
    md = to_markdown(config, results, st, paper, command)
    write_json(out / "bench.json", doc)
    write_text(out / "bench.csv", csv_text)
    write_text(out / "tables.md", md)
    return doc
