"""``jerklib plan CASE.toml [--algorithm iwoa-pso] [--seed 0] [--pop 30] [--iters 100] [--kt 0.7]
[--elastic 0.3] [--rate 100] [--no-baselines] --out DIR``.

Writes result.json, trajectory.csv, baselines.json, recording.rrd and report.html into DIR.
Exit status 3 (with result.json still written, marked infeasible) when the limits cannot be met
within the interval bounds.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

from jerklib.case import load_case
from jerklib.cli.evaluate import positive_rate
from jerklib.errors import InfeasibleError, JerklibError
from jerklib.evaluation import evaluate, trajectory_csv
from jerklib.outputs.files import write_outputs
from jerklib.planning import plan, settings_with


def _positive_int(name):
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise JerklibError(f"{name} must be a positive integer, got {text!r}") from None
        if value < 1:
            raise JerklibError(f"{name} must be a positive integer, got {value}")
        return value
    return parse


def _float(text, ok, what):
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and ok(value)):
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
    return value


def _unit_float(text):
    return _float(text, lambda v: 0 <= v <= 1, "a number in [0, 1]")


def _positive_float(text):
    return _float(text, lambda v: v > 0, "a positive number")


def add_arguments(p) -> None:
    p.add_argument("case", help="case file (.toml)")
    p.add_argument("--algorithm", help="optimizer (default: the case's, iwoa-pso)")
    p.add_argument("--seed", type=int, help="random seed (default: the case's, 0)")
    p.add_argument("--pop", type=str, help="population size (default: the case's, 30)")
    p.add_argument("--iters", type=str, help="iterations (default: the case's, 100)")
    p.add_argument("--kt", type=_unit_float, help="time weight K_T in [0, 1]; K_J = 1 - K_T")
    p.add_argument("--elastic", type=_positive_float, help="elastic coefficient (default 0.3)")
    p.add_argument("--rate", type=positive_rate, default=100.0,
                   help="sampling rate of trajectory.csv and the recording, Hz (default 100)")
    p.add_argument("--no-baselines", action="store_true",
                   help="skip the baselines (reference optimum, minimum time, TOPP-RA, Ruckig, "
                        "Pareto front)")
    p.add_argument("--out", required=True, help="output folder")


def run(args) -> int:
    case = load_case(args.case)
    pop = _positive_int("--pop")(args.pop) if args.pop is not None else None
    iters = _positive_int("--iters")(args.iters) if args.iters is not None else None
    if args.seed is not None and args.seed < 0:
        raise JerklibError(f"--seed must be a non-negative integer, got {args.seed}")
    case = settings_with(case, algorithm=args.algorithm, seed=args.seed, population=pop,
                         iterations=iters, k_t=args.kt, elastic=args.elastic)
    result = plan(case)
    before = evaluate(case, case.reference_intervals) if case.reference_intervals is not None \
        else None
    files = {
        "result.json": json.dumps(result.to_dict(), indent=2) + "\n",
        "trajectory.csv": trajectory_csv(case, result.evaluation.trajectory, args.rate),
    }
    if not result.feasible:
        write_outputs(args.out, files)
        raise InfeasibleError(f"{result.infeasibility_message()}; wrote {args.out}/result.json")

    from jerklib.outputs.assemble import baselines_for, recording_for, report_for

    baselines = None if args.no_baselines else baselines_for(case, result)
    with tempfile.TemporaryDirectory() as tmp:
        rrd = Path(tmp) / "recording.rrd"
        recording_for(rrd, case, result, before, baselines, rate=args.rate)
        files["recording.rrd"] = rrd
        if baselines is not None:
            files["baselines.json"] = json.dumps(baselines["summary"], indent=2) + "\n"
        files["report.html"] = report_for(case, result, before, baselines)
        write_outputs(args.out, files)
    r = result.to_dict()
    msg = (f"{case.optimizer.algorithm}: T = {r['total_time']:.4g} s, objective "
           f"{r['objective']:.6g} in {r['wall_time_s']:.3f} s")
    if baselines is not None:
        ref = baselines["summary"]["reference_optimum"]
        msg += f"; gap to the exact optimum {ref['gap_percent']:.3g}%"
    print(msg, file=sys.stdout)
    print(f"wrote {', '.join(sorted(files))} to {args.out}/")
    print(f"open: rerun {args.out}/recording.rrd   and   {args.out}/report.html in a browser")
    return 0
