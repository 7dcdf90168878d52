"""``jerklib plan CASE --algorithm slsqp`` with every baseline, as a command, on one or more
checkouts side by side (issue 10's 6-via-point target: under 2 s).

    git worktree add /tmp/old REV
    .venv/bin/python benchmarks/bench_plan_command.py /tmp/old . [--via 6] [--runs 5]

Each round runs every checkout once, in turn, as ``python -m jerklib plan`` from a temporary
folder with ``PYTHONPATH`` set to the checkout (byte code compiled first, as after a user's
first run); the case is ``bench_long_paths.random_case(VIA)`` written out by
``bench_gradient_planner.write_case`` (``--case FILE`` for another). Each round also times a
fixed pure-Python loop, so that a slow moment of the shared machine shows. Prints per checkout
the median wall time (range), the median CPU time of the command and its worker (user + sys),
and the ratio of the medians to the first checkout's.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from jerklib.outputs import markdown

HERE = Path(__file__).resolve().parent


def reference_loop() -> float:
    t0 = time.perf_counter()
    x = 0
    for i in range(5_000_000):
        x += i
    return time.perf_counter() - t0


def run(checkout: Path, case: Path, extra: list) -> tuple[float, float]:
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "jerklib", "plan", str(case), "--algorithm",
                            "slsqp", "--out", "out", *extra], cwd=tmp, env=env,
                           capture_output=True, text=True)
        wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"{checkout}: exit {r.returncode}: {r.stderr.strip()}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    p = argparse.ArgumentParser()
    p.add_argument("checkouts", nargs="+", type=Path)
    p.add_argument("--via", type=int, default=6)
    p.add_argument("--case", type=Path)
    p.add_argument("--runs", type=int, default=5)
    args, extra = p.parse_known_args()
    checkouts = [c.resolve() for c in args.checkouts]
    for c in checkouts:
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(c / "jerklib")],
                       check=True)
        where = subprocess.run([sys.executable, "-c", "import jerklib; print(jerklib.__file__)"],
                               env={**os.environ, "PYTHONPATH": str(c)}, capture_output=True,
                               text=True, cwd=tempfile.gettempdir()).stdout.strip()
        if not where.startswith(str(c)):
            raise SystemExit(f"{c}: PYTHONPATH does not select it (jerklib from {where})")
    with tempfile.TemporaryDirectory() as folder:
        case = args.case
        if case is None:
            sys.path.insert(0, str(HERE))
            from bench_gradient_planner import write_case
            from bench_long_paths import random_case

            import jerklib

            case = write_case(random_case(args.via, jerklib.example_case("paper")),
                              Path(folder))
        case = case.resolve()
        walls = {c: [] for c in checkouts}
        cpus = {c: [] for c in checkouts}
        for k in range(args.runs):
            loop = reference_loop()
            cells = []
            for c in checkouts:
                wall, cpu = run(c, case, extra)
                walls[c].append(wall)
                cpus[c].append(cpu)
                cells.append(f"{c.name or c}: {wall:.2f} s ({cpu:.2f} s CPU)")
            print(f"round {k + 1}: reference loop {loop:.3f} s, load {os.getloadavg()[0]:.2f}; "
                  + "; ".join(cells), flush=True)
    first = statistics.median(walls[checkouts[0]])
    print("\n" + markdown.header(["checkout", "wall, median (range)", "CPU, median",
                                  "wall / first"]))
    for c in checkouts:
        w = statistics.median(walls[c])
        print(markdown.row([c, f"{w:.2f} s ({min(walls[c]):.2f}-{max(walls[c]):.2f})",
                            f"{statistics.median(cpus[c]):.2f} s", f"{w / first:.2f}"]))


if __name__ == "__main__":
    main()
