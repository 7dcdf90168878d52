"""Time ``jerklib bench`` locally and on a two-worker dask ``LocalCluster``; compare the records.

Usage::

    .venv/bin/python benchmarks/bench_cluster.py                 # Experiment 1 (7 x 23 x 20)
    .venv/bin/python benchmarks/bench_cluster.py --runs 30 --dim 100 \\
        --functions F1,F2,F3,F4,F5,F6,F7,F8,F9,F10,F11,F12,F13   # the 100-dimension suite

Each run starts from an empty task folder (nothing is resumed). The cluster has two worker
processes with one thread each, on this machine. Prints the wall times and whether the records
(everything but ``wall_s``) are identical.
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from jerklib.cli import main as jerklib


def bench(extra: list[str], out: Path, *more: str) -> float:
    tasks = Path(tempfile.mkdtemp(prefix="bench-tasks-"))
    try:
        t0 = time.perf_counter()
        code = jerklib(["bench", *extra, *more, "--tasks", str(tasks), "--out", str(out)])
        wall = time.perf_counter() - t0
    finally:
        shutil.rmtree(tasks, ignore_errors=True)
    if code != 0:
        raise SystemExit(f"jerklib bench exited {code}")
    return wall


def records(out: Path) -> list[dict]:
    doc = json.loads((out / "bench.json").read_text())
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in doc["records"]]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--functions")
    ap.add_argument("--runs", default="20")
    ap.add_argument("--dim")
    ap.add_argument("--block")
    ap.add_argument("--skip-local", action="store_true", help="time the cluster run only")
    ap.add_argument("--skip-cluster", action="store_true", help="time the local run only")
    args = ap.parse_args(argv)
    extra = ["--runs", args.runs]
    for name in ("functions", "dim", "block"):
        if getattr(args, name):
            extra += [f"--{name}", getattr(args, name)]
    work = Path(tempfile.mkdtemp(prefix="bench-cluster-"))
    times = {}
    if not args.skip_local:
        times["local pool (2 processes)"] = bench(extra, work / "local")
    if not args.skip_cluster:
        from distributed import LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster:
            times["LocalCluster (2 workers x 1 thread)"] = bench(
                extra, work / "dask", "--scheduler", cluster.scheduler_address)
    for what, wall in times.items():
        print(f"{what}: {wall:.1f} s wall")
    if len(times) == 2:
        same = records(work / "local") == records(work / "dask")
        print(f"records identical (wall_s aside): {same}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
