"""``jerklib plan CASE.toml | --example paper [--algorithm iwoa-pso|slsqp] [--polish] [--seed 0]
[--pop 30] [--iters 100] [--kt 0.7] [--elastic 0.3] [--rate 100] [--no-baselines]
[--duration T] [--family spline|free_states] --out DIR``.

``--algorithm slsqp`` solves the constrained problem (Eq. (1)'s time and jerk terms, every limit
as a constraint) by multi-start SLSQP with exact gradients (``jerklib.planning.plan_slsqp``);
``--polish`` refines a metaheuristic's result by the same solver, and result.json's ``polish``
gives the points before and after.

Writes result.json, trajectory.csv, baselines.json, recording.rrd and report.html into DIR.
Exit status 3 (with result.json still written, marked infeasible) when the limits cannot be met
within the interval bounds. With ``--duration T`` no metaheuristic runs: the timing is the
minimum-jerk one of total time T (``jerklib.baselines.spline_family.plan_duration``, the
Pareto front's point at T), result.json says ``"algorithm": "min-jerk-at-duration"`` and
``requested_duration``; exit 3 naming the binding limit when T is below the minimum time.
``--family free_states`` (or ``[optimizer] family``) plans in the ``jerklib.free_states``
family (free via-point velocities and accelerations, quintic pieces) by SLSQP with exact
gradients (``jerklib.planning.plan_free_states``); result.json then has ``"family":
"free_states"`` and the pieces and knot states under ``free_states``, and trajectory.csv is
sampled from the pieces. The metaheuristics, ``--polish``, ``--pop`` and ``--iters`` optimise
the C4 spline only and are refused with it.
With baselines, on two cores or more, a second process (``jerklib.baselines.in_background``)
computes the minimum time and the Pareto front while the plan runs, TOPP-RA while Ruckig runs,
the recording and the report's joint figures while the free_states minimum time is computed,
then half of the free_states front's points, and last the report page; ending the command
(Ctrl-C, SIGTERM, a crash) ends it too.
On a terminal, a run longer than two seconds shows one status line on stderr (nothing
otherwise). A baseline that fails is recorded in baselines.json with its error
(and named on stderr); the plan's own files are written all the same.
"""

from __future__ import annotations

import os
import shlex
import sys
from contextlib import ExitStack
from pathlib import Path

from jerklib.case import GRADIENT_ALGORITHMS
from jerklib.cli import args as types
from jerklib.cli.progress import Status
from jerklib.errors import InfeasibleError, InputError
from jerklib.evaluation import evaluate, sample_count, write_trajectory_csv
from jerklib.outputs.files import OutputSet
from jerklib.outputs.ros2 import case_record
from jerklib.planning import plan, settings_with


def _rerun_command() -> str:
    """The Rerun viewer beside this Python (the venv's), as a path that works from here."""
    exe = Path(sys.executable).with_name("rerun")
    if not exe.exists():
        return "rerun"
    try:
        rel = os.path.relpath(exe)
    except ValueError:  # another drive (Windows)
        return shlex.quote(str(exe))
    return shlex.quote(rel if os.sep in rel else os.path.join(os.curdir, rel))  # typed as is


def add_arguments(p) -> None:
    types.add_case_argument(p)
    p.add_argument("--algorithm",
                   help="optimizer (default: the case's, iwoa-pso): a metaheuristic, or slsqp "
                        "(multi-start SLSQP with exact gradients, the limits as constraints)")
    p.add_argument("--polish", action="store_true",
                   help="polish the metaheuristic's result by SLSQP with exact gradients and "
                        "keep the better one (result.json reports both)")
    p.add_argument("--seed", type=types.seed, help="random seed (default: the case's, 0)")
    p.add_argument("--pop", type=types.positive_int,
                   help="population size (default: the case's, 30)")
    p.add_argument("--iters", type=types.positive_int,
                   help="iterations (default: the case's, 100)")
    p.add_argument("--kt", type=types.unit_float,
                   help="time weight K_T in [0, 1]; K_J = 1 - K_T")
    p.add_argument("--elastic", type=types.positive_float, help="elastic coefficient (default 0.3)")
    p.add_argument("--rate", type=types.rate, default=100.0,
                   help="sampling rate of trajectory.csv and the recording, Hz (default 100)")
    p.add_argument("--no-baselines", action="store_true",
                   help="skip the baselines (reference optimum, minimum time, TOPP-RA, Ruckig, "
                        "Pareto front)")
    p.add_argument("--duration", type=types.positive_float, metavar="T",
                   help="total time T, s: return the minimum-jerk timing of that duration "
                        "(SLSQP, every limit held) instead of running the optimizer")
    p.add_argument("--family", choices=("spline", "free_states"),
                   help="trajectory family (default: the case's, spline = the paper's C4 "
                        "spline): free_states frees the via-point velocities and accelerations "
                        "(jerklib.free_states; solved by SLSQP with exact gradients)")
    p.add_argument("--out", required=True, help="output folder")


def run(args) -> int:
    case = types.case_from_args(args)
    family = args.family or case.optimizer.family
    if family == "free_states":
        given = [f for f, v in (("--pop", args.pop), ("--iters", args.iters),
                                ("--polish", args.polish or None), ("--seed", args.seed))
                 if v is not None]
        if args.algorithm not in (None, "slsqp"):
            given.insert(0, f"--algorithm {args.algorithm}")
        if given:
            raise InputError(f"--family free_states is solved by SLSQP with exact gradients "
                             f"from fixed starts; {given[0]} applies to the metaheuristics, "
                             "which optimise the C4 spline's intervals only: drop it")
    if args.duration is not None:
        given = [f for f, v in (("--algorithm", args.algorithm), ("--seed", args.seed),
                                ("--pop", args.pop), ("--iters", args.iters),
                                ("--polish", args.polish or None)) if v is not None]
        if given:
            raise InputError(f"--duration runs no optimizer, so {given[0]} has no effect; "
                             "drop one of them")
    case = settings_with(case, algorithm=args.algorithm, seed=args.seed, population=args.pop,
                         iterations=args.iters, k_t=args.kt, elastic=args.elastic,
                         family=args.family)
    if case.optimizer.algorithm in GRADIENT_ALGORITHMS:
        given = [f for f, v in (("--pop", args.pop), ("--iters", args.iters),
                                ("--polish", args.polish or None)) if v is not None]
        if given:
            raise InputError(f"--algorithm {case.optimizer.algorithm} is a local solver with "
                             f"no population or iterations to set, so {given[0]} has no "
                             "effect; drop it")
    with OutputSet(args.out, command=args.command_line) as outputs, \
            Status("jerklib plan") as status, ExitStack() as background:
        independent = worker = None
        if _in_background(args):
            from jerklib.baselines import in_background, independent_baselines

            worker = background.enter_context(in_background())
            if args.duration is None:
                independent = worker.submit(independent_baselines, case)
        if family == "free_states":
            from jerklib.planning import plan_free_states

            status.update("free_states: multi-start SLSQP, exact gradients")
            result = plan_free_states(case, duration=args.duration)
        elif args.duration is not None:
            from jerklib.baselines.spline_family import plan_duration

            status.update(f"minimum-jerk timing of T = {args.duration:g} s")
            result = plan_duration(case, args.duration)
        else:
            opt = case.optimizer
            if opt.algorithm in GRADIENT_ALGORITHMS:
                status.update(f"{opt.algorithm}: multi-start, exact gradients")
            result = plan(case, callback=status.optimizer_callback(opt.algorithm, opt.iterations),
                          polish=args.polish)
        sample_count(result.evaluation.metrics.total_time, args.rate)
        before = evaluate(case, case.reference_intervals) \
            if case.reference_intervals is not None else None
        outputs.write_json("result.json", {**result.to_dict(), "case": case_record(case),
                                           "run_id": outputs.run_id})
        with open(outputs.path("trajectory.csv"), "w", encoding="utf-8", newline="") as fh:
            write_trajectory_csv(fh, case, result.evaluation.trajectory, args.rate)
        if not result.feasible:
            outputs.commit()
            raise InfeasibleError(
                f"{result.infeasibility_message()}; wrote {args.out}/result.json"
            )

        from jerklib.baselines import run_baselines
        from jerklib.outputs.recording import RECORDED_MOTIONS, record_plan
        from jerklib.outputs.report import (
            SHOWN_MOTIONS,
            draft_curves,
            draft_report,
            drafted_with,
            write_report,
        )

        def sent(baselines):  # to the worker: only the motions it draws or records
            return None if baselines is None \
                else baselines.with_motions(RECORDED_MOTIONS + SHOWN_MOTIONS)

        status.update("baselines (reference optimum, minimum time, TOPP-RA, Ruckig, Pareto "
                      "front)")
        drafts, pending = [], []  # pending: the worker's files, waited for before the commit
        recording = outputs.path("recording.rrd")

        def draft(baselines) -> None:
            # what needs only the baselines known so far, made (in the worker, if any) while
            # the last ones are computed
            if worker is None:
                status.update("recording")
                record_plan(recording, case, result, before, baselines, rate=args.rate)
                drafts.append(draft_report(case, result, before, baselines))
            else:
                shown = sent(baselines)
                pending.append(worker.submit(record_plan, recording, case, result, before,
                                             shown, args.rate))
                drafts.append((baselines, worker.submit(draft_curves, case, result, before,
                                                        shown)))
            status.update("the last baselines")

        if args.no_baselines:
            baselines = None
            draft(None)
        else:
            baselines = run_baselines(case, result, independent, worker, while_waiting=draft)
        status.update("report")
        if worker is None:
            outputs.write_text("report.html", drafts[0](baselines))
        else:  # the worker, which drafted the joint figures, writes the page
            partial, curves = drafts[0]
            pending.append(worker.submit(write_report, outputs.path("report.html"), case, result,
                                         before, sent(baselines),
                                         curves() if drafted_with(partial, baselines) else None))
        if baselines is not None:
            outputs.write_json("baselines.json", baselines.to_dict())
        for wait in pending:
            wait()
        files = outputs.files
        outputs.commit()
    r = result.to_dict()
    msg = (f"{result.algorithm}: T = {r['total_time']:.4g} s, objective "
           f"{r['objective']:.6g} in {r['wall_time_s']:.3f} s")
    if result.polish is not None:
        b = result.polish["before"]
        msg += (f" (polished by SLSQP from T = {b['total_time']:.4g} s, objective "
                f"{b['objective']:.6g})")
    ref = baselines.get("reference_optimum") if baselines is not None else None
    if ref is not None and ref.details.get("gap_percent") is not None:
        msg += f"; gap to the exact optimum {ref.details['gap_percent']:.3g}%"
    print(msg, file=sys.stdout)
    for key, reason in (baselines.failures if baselines is not None else {}).items():
        print(f"jerklib plan: warning: baseline {key} failed ({reason}); recorded in "
              "baselines.json", file=sys.stderr)
    print(f"wrote {', '.join(files)} to {args.out}/")
    print(f"open: {_rerun_command()} {shlex.quote(f'{args.out}/recording.rrd')}   and   "
          f"{args.out}/report.html in a browser")
    return 0


def _in_background(args) -> bool:
    """Whether the baselines use a second process: the minimum time and the Pareto front run
    there while the plan runs (not with ``--duration``, whose plan computes the minimum time
    itself), the recording and the report while the last baselines are computed here (the
    module docstring lists the parts). Only with baselines and on two cores or more."""
    return not args.no_baselines and (os.cpu_count() or 1) >= 2
