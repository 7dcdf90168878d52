"""The free_states family's minimum time under other SLSQP settings (issue 10, third pass).

    .venv/bin/python benchmarks/bench_free_states_min_time.py

On the paper's case and two random smooth paths (``bench_long_paths.random_case`` with 6 and 5
via points), each from the start ``run_baselines`` uses (Ruckig's optimized via-point states),
``free_states.min_time`` with the default settings and with each variant of the working-set
screening threshold (``SCREEN``), the iteration cap per round (``MAXITER["time"]``), the number
of working-set rounds (``WORKING_SET_ROUNDS``) and a shorter cap for the rounds after the first;
and, as another start, the one-piece family's minimum time (from the same Ruckig states) split
into two pieces, at caps of 20, 30 and 60 (its wall time includes the one-piece solve).
Prints T, its change against the default in %, the wall time and the SLSQP iterations, or
"infeasible" where no start ends within the limits. Single-threaded BLAS.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

from bench_long_paths import random_case  # noqa: E402

import jerklib  # noqa: E402
from jerklib import free_states as fs  # noqa: E402
from jerklib.baselines import run_baselines  # noqa: E402
from jerklib.errors import InfeasibleError  # noqa: E402
from jerklib.outputs.markdown import header, row  # noqa: E402
from jerklib.planning import plan, settings_with  # noqa: E402

VARIANTS = [  # (label, SCREEN, MAXITER["time"], WORKING_SET_ROUNDS, cap of the later rounds)
    ("default", fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS, None),
    ("screen 0.3", 0.3, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS, None),
    ("screen 0.7", 0.7, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS, None),
    ("cap 30", fs.SCREEN, 30, fs.WORKING_SET_ROUNDS, None),
    ("cap 40", fs.SCREEN, 40, fs.WORKING_SET_ROUNDS, None),
    ("cap 120", fs.SCREEN, 120, fs.WORKING_SET_ROUNDS, None),
    ("2 rounds", fs.SCREEN, fs.MAXITER["time"], 2, None),
    ("later rounds 40", fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS, 40),
    ("later rounds 20", fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS, 20),
    ("one-piece start, cap 20", fs.SCREEN, 20, fs.WORKING_SET_ROUNDS, "one-piece"),
    ("one-piece start, cap 30", fs.SCREEN, 30, fs.WORKING_SET_ROUNDS, "one-piece"),
    ("one-piece start, cap 60", fs.SCREEN, 60, fs.WORKING_SET_ROUNDS, "one-piece"),
]


def main():
    paper = jerklib.example_case("paper")
    cases = {"paper": paper, "random 6": random_case(6, paper), "random 5": random_case(5, paper)}
    starts = {}
    for name, case in cases.items():
        case = cases[name] = settings_with(case, algorithm="slsqp")
        result = plan(case)
        rk = run_baselines(case, result).entries["ruckig_optimized_states"]
        starts[name] = (result.weights, rk)
    solve, defaults = fs.solve, (fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS)
    reference = {}
    print(header(["variant", *cases]))
    for label, screen, cap, rounds, later in VARIANTS:
        fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS = screen, cap, rounds
        if isinstance(later, int):
            def capped(problem, start, maxiter=60, later=later, rounds=rounds):
                # the first round as set, each later one from the previous round's end
                fs.WORKING_SET_ROUNDS = 1
                r = solve(problem, start, maxiter)
                nit = r.nit
                for _ in range(rounds - 1):
                    util = problem.utilization(problem.pack(r.states))
                    if util.max() <= 1 + fs.VIOLATION_TOL:
                        break
                    r = solve(problem, r.states, later)
                    nit += r.nit
                fs.WORKING_SET_ROUNDS = rounds
                return fs.LocalSolve(r.states, r.fun, r.max_utilization, r.success, nit,
                                     r.message)
            fs.solve = capped
        cells = []
        for name, case in cases.items():
            weights, rk = starts[name]
            pieces = 1 if later == "one-piece" else fs.DEFAULT_PIECES
            start = fs.from_states(case, rk.details["segment_durations"],
                                   rk.details["via_velocities"], rk.details["via_accelerations"],
                                   pieces, rk.motion)
            t0 = time.perf_counter()
            try:
                if later == "one-piece":
                    fs.MAXITER["time"] = defaults[1]
                    one = fs.min_time(case, 1, [("Ruckig", start)], weights)
                    fs.MAXITER["time"] = cap
                    start = one.states.refined(fs.DEFAULT_PIECES)
                r = fs.min_time(case, fs.DEFAULT_PIECES, [("Ruckig", start)], weights)
            except InfeasibleError:
                cells.append(f"infeasible ({time.perf_counter() - t0:.2f} s)")
                continue
            wall = time.perf_counter() - t0
            ref = reference.setdefault(name, r.total_time)
            cells.append(f"{r.total_time:.4f} s ({100 * (r.total_time / ref - 1):+.2f} %), "
                         f"{wall:.2f} s, {r.iterations} it.")
        fs.solve = solve
        print(row([label, *cells]), flush=True)
    fs.SCREEN, fs.MAXITER["time"], fs.WORKING_SET_ROUNDS = defaults


if __name__ == "__main__":
    main()
