"""``jerklib evaluate CASE.toml --intervals 6,6,6,6,6 [--rate 100] --out DIR``."""

import math
from argparse import ArgumentTypeError

from jerklib.cli import args as types
from jerklib.errors import InputError
from jerklib.evaluation import evaluate, write_trajectory_csv
from jerklib.outputs.files import OutputSet
from jerklib.outputs.ros2 import case_record
from jerklib.planning import percent
from jerklib.validation import parse_number


def intervals(text: str) -> list[float]:
    """``--intervals`` ("6,6,6,6,6"): positive finite numbers of seconds."""
    values = [parse_number(x) for x in text.split(",")]  # the TOML/JSON grammar
    if None in values:
        raise ArgumentTypeError(f"must be comma-separated numbers of seconds, got {text!r}")
    for i, v in enumerate(values):
        if not (0 < v < math.inf):
            raise ArgumentTypeError(f"entry {i + 1} must be a finite positive number, got {v}")
    return values


def write_result(outputs: OutputSet, case, result: dict, trajectory, rate: float) -> None:
    """``result.json`` (`result` with the case and the run id) and, unless ``trajectory`` is
    None, ``trajectory.csv``."""
    outputs.write_json("result.json", {**result, "case": case_record(case),
                                       "run_id": outputs.run_id})
    if trajectory is not None:
        with open(outputs.path("trajectory.csv"), "w", encoding="utf-8", newline="") as fh:
            write_trajectory_csv(fh, case, trajectory, rate)


def add_arguments(p) -> None:
    types.add_case_argument(p)
    p.add_argument("--intervals", type=intervals,
                   help="comma-separated interval times in s (default: the case's "
                        "reference_intervals)")
    p.add_argument("--rate", type=types.rate, default=100.0,
                   help="sampling rate of trajectory.csv in Hz (default 100)")
    p.add_argument("--out", required=True, help="output folder")


def run(args) -> int:
    case = types.case_from_args(args)
    if args.intervals is None and case.reference_intervals is None:
        raise InputError("--intervals is required: the case has no [path] reference_intervals")
    given = args.intervals or case.reference_intervals.tolist()
    if len(given) != case.n_intervals:
        raise InputError(f"--intervals has {len(given)} entries; the case has "
                         f"{case.n_intervals} intervals")
    ev = evaluate(case, given)
    result = ev.to_dict()
    with OutputSet(args.out, command=args.command_line) as outputs:
        write_result(outputs, case, result, ev.trajectory, args.rate)
        outputs.commit()
    status = "feasible" if ev.feasible else "INFEASIBLE"
    kind, j, u = ev.binding()
    print(
        f"T = {result['total_time']:.4g} s, {status}; highest utilization {percent(u)} "
        f"({kind}, joint {j + 1}); wrote {args.out}/result.json and trajectory.csv"
    )
    return 0
