"""``independent_in_background``: the minimum time and the Pareto front in a second process
(``jerklib plan`` on long paths) give what the same calls give in this one, and the worker
does not outlive the block."""

import os
import time

import numpy as np
import pytest

from jerklib.baselines import (
    BaselineSummary,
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


def test_leaving_early_stops_the_worker(short):
    before = _children()
    with independent_in_background(short):
        pass  # not waited for
    deadline = time.time() + 10
    while _children() - before and time.time() < deadline:
        time.sleep(0.1)
    assert not _children() - before


def test_plan_with_the_background_worker_prints_no_traceback(tmp_path, short):
    import subprocess
    import sys

    np.savetxt(tmp_path / "path.csv", short.via_points, delimiter=",", header="q1,q2,q3",
               comments="")
    lim = short.limits
    (tmp_path / "case.toml").write_text(
        f'[path]\nvia_points_file = "path.csv"\n[limits]\nvelocity = {lim.velocity.tolist()}\n'
        f"acceleration = {lim.acceleration.tolist()}\njerk = {lim.jerk.tolist()}\n",
        encoding="utf-8")
    code = ("import jerklib.cli.plan as cp\ncp.BACKGROUND_INTERVALS = 1\n"
            "from jerklib.cli import main\n"
            "raise SystemExit(main(['plan', 'case.toml', '--algorithm', 'slsqp', '--out', "
            "'out']))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and not r.stderr.strip(), r.stderr
    assert (tmp_path / "out" / "baselines.json").exists()
