"""``jerklib bench``: Experiment 1 (23 benchmark functions x 7 algorithms, Tables 4-6).

Writes ``DIR/bench.json`` (every record, convergence curves, statistics), ``DIR/bench.csv`` (one
row per algorithm and function) and ``DIR/tables.md`` (our Tables 4-6 beside the paper's). The
experiment logic is in ``jerklib.experiments.runner``; this module adds the command line, the
progress bar and the checkout's commit to the record's ``meta``.
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
from pathlib import Path

from jerklib.cli.args import names
from jerklib.cli.progress import Progress
from jerklib.errors import InputError
from jerklib.experiments import functions
from jerklib.experiments.config import ALGORITHM_ORDER, BenchConfig
from jerklib.experiments.runner import bench

RESULT_PATHS = ("jerklib/optimizers", "jerklib/experiments")
"""The code the results depend on: local changes there mark the commit ``-dirty``."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``jerklib bench``."""
    parser.add_argument("--algorithms", type=names, default=ALGORITHM_ORDER,
                        help="comma-separated algorithm names (default: all seven: "
                             + ",".join(ALGORITHM_ORDER) + ")")
    parser.add_argument("--functions", type=names, default=functions.NAMES,
                        help="comma-separated function names (default: F1..F23)")
    parser.add_argument("--runs", type=int, default=20, help="independent runs per pair (20)")
    parser.add_argument("--iters", type=int, default=500, help="iterations per run (500)")
    parser.add_argument("--pop", type=int, default=30, help="population size (30)")
    parser.add_argument("--seed", type=int, default=0,
                        help="root seed; run r of algorithm a on Fk uses "
                             "SeedSequence([seed, a, k, r]) (0)")
    parser.add_argument("--jobs", type=int, default=None,
                        help="worker processes (default: os.cpu_count()); results do not "
                             "depend on it")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="output folder for bench.json, bench.csv, tables.md")


def run(args: argparse.Namespace) -> int:
    """Run the experiment; input errors raise ``InputError`` (exit status 2)."""
    config = BenchConfig(algorithms=tuple(args.algorithms), functions=tuple(args.functions),
                         runs=args.runs, iters=args.iters, pop=args.pop, seed=args.seed)
    if args.jobs is not None and args.jobs < 1:
        raise InputError(f"--jobs {args.jobs}; expected --jobs >= 1")
    command = "jerklib bench " + " ".join(shlex.quote(a) for a in _argv(args))
    progress = Progress(len(config.algorithms) * len(config.functions))
    bench(config, args.out, jobs=args.jobs, progress=progress,
          meta={"command": command, "git_commit": git_commit()})
    progress.close()
    return 0


def _argv(args: argparse.Namespace) -> list[str]:
    """A canonical command line for the record (the options that affect the results)."""
    out = []
    if tuple(args.algorithms) != ALGORITHM_ORDER:
        out += ["--algorithms", ",".join(args.algorithms)]
    if tuple(args.functions) != functions.NAMES:
        out += ["--functions", ",".join(args.functions)]
    for name, default in (("runs", 20), ("iters", 500), ("pop", 30), ("seed", 0)):
        if getattr(args, name) != default:
            out += [f"--{name}", str(getattr(args, name))]
    if args.jobs is not None:
        out += ["--jobs", str(args.jobs)]
    return out + ["--out", str(args.out)]


def git_commit() -> str | None:
    """The commit of the checkout jerklib runs from (``-dirty``: local changes to the code the
    results depend on); ``None`` when it does not run from a git checkout (an installed wheel)
    or git is missing."""
    root = Path(__file__).resolve().parents[2]
    try:
        def git(*argv: str) -> str:
            return subprocess.run(["git", *argv], cwd=root, capture_output=True, text=True,
                                  timeout=5, check=True).stdout.strip()

        if Path(git("rev-parse", "--show-toplevel")).resolve() != root:
            return None  # e.g. site-packages inside some other repository
        head = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--", *RESULT_PATHS)
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "")
