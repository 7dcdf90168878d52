"""``in_background``: the minimum time and the Pareto front (while the plan runs), TOPP-RA and
half of the free_states front in a second process, as ``jerklib plan`` runs them (with the
recording and the report, made there while the free_states minimum time is computed here),
give what the same calls give in this one; a worker that dies is replaced by this process, and
no worker outlives the block."""

import os
import time
from pathlib import Path

import numpy as np
import pytest

from jerklib.baselines import (
    ORDER,
    BaselineSummary,
    ParetoFront,
    in_background,
    independent_baselines,
    independent_in_background,
    run_baselines,
)
from jerklib.case import Case
from jerklib.limits import Limits
from jerklib.planning import plan, settings_with


@pytest.fixture(scope="module")
def short(case):
    rng = np.random.default_rng(3)  # 6 via points, 3 joints: quick, free_states included
    P = np.vstack([np.zeros(3), np.cumsum(rng.normal(0, 8, (5, 3)), axis=0)])
    limits = Limits(velocity=case.limits.velocity[:3], acceleration=case.limits.acceleration[:3],
                    jerk=case.limits.jerk[:3])
    return Case(name="6 via points", via_points=P, boundary={}, limits=limits)


def _children() -> set[int]:
    me = str(os.getpid())
    out = set()
    for proc in os.listdir("/proc"):
        if proc.isdigit():
            try:
                with open(f"/proc/{proc}/stat") as fh:
                    if fh.read().rsplit(")", 1)[1].split()[1] == me:
                        out.add(int(proc))
            except OSError:
                continue
    return out


def test_background_equals_in_process(short):
    here_min, here_front = independent_baselines(short)
    before = _children()
    with independent_in_background(short) as result:
        there_min, there_front = result()
    assert isinstance(there_min, BaselineSummary)
    np.testing.assert_array_equal(there_min.intervals, here_min.intervals)
    np.testing.assert_array_equal(there_front.total_time, here_front.total_time)
    np.testing.assert_array_equal(there_front.mean_jerk_squared, here_front.mean_jerk_squared)
    deadline = time.time() + 10
    while _children() - before and time.time() < deadline:
        time.sleep(0.1)
    assert not _children() - before, "the worker outlived the block"


def test_run_baselines_with_the_background_result(short):
    result = plan(settings_with(short, algorithm="slsqp"))
    with independent_in_background(short) as independent:
        b = run_baselines(short, result, independent)
    alone = run_baselines(short, result)
    assert b.get("min_time").total_time == alone.get("min_time").total_time
    assert b.front.total_time.tolist() == alone.front.total_time.tolist()


def test_with_motions_keeps_only_the_motions_asked_for(short):
    """What ``jerklib plan`` sends its worker: the same baselines, with the sampled motions of
    the entries asked for only (the same objects); the JSON document is unchanged."""
    b = run_baselines(short, plan(settings_with(short, algorithm="slsqp")))
    kept = b.with_motions(("toppra", "ruckig_stops"))
    assert kept.entries.keys() == b.entries.keys()
    stripped = 0
    for key, entry in b.entries.items():
        if key in ("toppra", "ruckig_stops") or getattr(entry, "motion", None) is None:
            assert kept.entries[key] is entry
        else:
            assert kept.entries[key].motion is None
            stripped += 1
    assert b.get("toppra").motion is not None and stripped >= 3
    assert kept.to_dict() == b.to_dict()
    assert kept.pareto is b.pareto and kept.free_states_pareto is b.free_states_pareto


def test_leaving_early_stops_the_worker(short):
    before = _children()
    with independent_in_background(short):
        pass  # not waited for
    deadline = time.time() + 10
    while _children() - before and time.time() < deadline:
        time.sleep(0.1)
    assert not _children() - before


def _write_case(folder: Path, case: Case) -> Path:
    """``case`` as ``folder/case.toml`` with its via points in ``folder/path.csv``."""
    np.savetxt(folder / "path.csv", case.via_points, delimiter=",",
               header=",".join(f"q{j + 1}" for j in range(case.n_joints)), comments="")
    lim = case.limits
    path = folder / "case.toml"
    path.write_text(
        f'[path]\nvia_points_file = "path.csv"\n[limits]\nvelocity = {lim.velocity.tolist()}\n'
        f"acceleration = {lim.acceleration.tolist()}\njerk = {lim.jerk.tolist()}\n",
        encoding="utf-8")
    return path


def test_plan_with_the_background_worker_prints_no_traceback(tmp_path, short):
    import subprocess
    import sys

    _write_case(tmp_path, short)
    r = subprocess.run([sys.executable, "-m", "jerklib", "plan", "case.toml", "--algorithm",
                        "slsqp", "--out", "out"], capture_output=True, text=True,
                       cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and not r.stderr.strip(), r.stderr
    import json

    b = json.loads((tmp_path / "out" / "baselines.json").read_text())
    assert b["free_states_min_time"]["feasible"] and b["free_states_pareto_front"]["total_time"]


def test_free_states_in_the_worker_equal_those_computed_here(short):
    result = plan(settings_with(short, algorithm="slsqp"))
    seen = []

    def waiting(partial):
        seen.append(list(partial.entries))

    with in_background() as worker:
        there = run_baselines(short, result, background=worker, while_waiting=waiting)
    here = run_baselines(short, result)
    assert seen and "free_states_min_time" not in seen[0] and "toppra" in seen[0]
    assert list(there.entries) == [k for k in ORDER if k in there.entries]
    assert list(there.entries) == list(here.entries)
    a, b = there.get("free_states_min_time"), here.get("free_states_min_time")
    assert a is not None and a.total_time == b.total_time
    assert isinstance(there.free_states_pareto, ParetoFront)
    assert there.free_states_pareto.total_time.tolist() == \
        here.free_states_pareto.total_time.tolist()
    assert there.free_states_pareto.mean_jerk_squared.tolist() == \
        here.free_states_pareto.mean_jerk_squared.tolist()


PARENT = os.getpid()


def _dies_in_a_worker(x: int) -> int:
    if os.getpid() != PARENT:
        os._exit(1)
    return 2 * x


def test_a_dead_worker_is_replaced_by_this_process():
    before = _children()
    with in_background() as worker:
        assert worker.submit(_dies_in_a_worker, 21)() == 42
        assert worker.submit(_dies_in_a_worker, 5)() == 10  # the pool is broken by now
    deadline = time.time() + 10
    while _children() - before and time.time() < deadline:
        time.sleep(0.1)
    assert not _children() - before


def _unpicklable_result(x: int):
    return (lambda: x) if os.getpid() != PARENT else 3 * x


def _raises(x: int):
    raise ValueError(f"no {x}")


def test_what_fails_in_the_worker_is_computed_here():
    with in_background() as worker:
        assert worker.submit(_unpicklable_result, 7)() == 21
        with pytest.raises(ValueError, match="no 4"):
            worker.submit(_raises, 4)()
        assert worker.submit(_dies_in_a_worker, 1)() == 2


def _without_wall_times(value):
    if isinstance(value, dict):
        return {k: _without_wall_times(v) for k, v in value.items() if "wall" not in k}
    if isinstance(value, list):
        return [_without_wall_times(v) for v in value]
    return value


def test_plan_s_files_are_those_of_one_process(tmp_path, short, monkeypatch):
    """``jerklib plan`` with its worker (which writes the recording and the report page) and
    in one process: the same baselines.json, trajectory.csv and report.html (but for its
    wall-time cells), and a recording that verifies."""
    import json
    import re
    import subprocess
    import sys

    from jerklib.cli import main
    from jerklib.cli import plan as plan_command

    _write_case(tmp_path, short)
    outs = {}
    for worker in (True, False):
        monkeypatch.setattr(plan_command, "_in_background", lambda args, w=worker: w)
        out = outs[worker] = tmp_path / f"out-{worker}"
        assert main(["plan", str(tmp_path / "case.toml"), "--algorithm", "slsqp",
                     "--out", str(out)]) == 0
    there, here = outs[True], outs[False]
    assert (there / "trajectory.csv").read_bytes() == (here / "trajectory.csv").read_bytes()
    assert _without_wall_times(json.loads((there / "baselines.json").read_text())) == \
        _without_wall_times(json.loads((here / "baselines.json").read_text()))
    timed = re.compile(r"<td>[0-9.e+-]+ s</td>|<td>[0-9.e+-]+</td></tr>")  # wall-time cells
    pages = [timed.subn("", (o / "report.html").read_text(encoding="utf-8"))
             for o in outs.values()]
    assert pages[0][0] == pages[1][0] and len(pages[0][0]) > 1_000_000
    assert 5 <= pages[0][1] <= 40  # the wall-time cells, not the page's numbers at large
    rerun = Path(sys.executable).with_name("rerun")
    r = subprocess.run([str(rerun), "rrd", "verify", str(there / "recording.rrd")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
