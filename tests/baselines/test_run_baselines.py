"""``run_baselines`` on a short path: every baseline, in ``ORDER``, computed in this process;
the free_states ones from the C4 spline's and Ruckig's entries; ``jerklib plan`` writes them
without a traceback and without a second process."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import children

from jerklib.baselines import (
    ORDER,
    BaselineSummary,
    ParetoFront,
    free_states_front,
    free_states_min_time,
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


@pytest.fixture(scope="module")
def planned(short):
    result = plan(settings_with(short, algorithm="slsqp"))
    return result, run_baselines(short, result)


def test_every_baseline_in_order(short, planned):
    result, b = planned
    assert list(b.entries) == [k for k in ORDER if k in b.entries]
    expected = {"reference_optimum", "min_time", "toppra", "ruckig_stops", "ruckig_via_states",
                "ruckig_via_states_scaled", "ruckig_optimized_states", "free_states_min_time"}
    assert set(b.entries) == expected  # no reference timing, not the paper's case
    assert not b.failures, b.failures
    assert b.get("reference_optimum").details["same_as_plan"]
    assert isinstance(b.pareto, ParetoFront) and isinstance(b.free_states_pareto, ParetoFront)


def test_free_states_from_the_other_entries(short, planned):
    """The free_states minimum time and front are those of their functions called with the
    entries ``run_baselines`` computed before them: from the C4 spline's minimum time, then
    from Ruckig's optimized states where that ends shorter."""
    result, b = planned
    _, first = free_states_min_time(short, result.weights, b.entries["min_time"], None)
    entry, fastest = free_states_min_time(short, result.weights, None,
                                          b.entries["ruckig_optimized_states"], best=first)
    assert isinstance(entry, BaselineSummary)
    assert entry.total_time == b.get("free_states_min_time").total_time
    assert entry.total_time <= b.get("min_time").total_time * (1 + 1e-9)
    front = free_states_front(short, result.weights, fastest, b.entries["min_time"], b.pareto)
    assert front.total_time.tolist() == b.free_states_pareto.total_time.tolist()
    assert front.mean_jerk_squared.tolist() == b.free_states_pareto.mean_jerk_squared.tolist()


def test_a_failing_baseline_leaves_the_others(short, planned, monkeypatch):
    import jerklib.baselines.external as external

    def broken(*args, **kwargs):
        raise RuntimeError("no ruckig (test)")

    monkeypatch.setattr(external, "ruckig_baseline", broken)
    result, alone = planned
    b = run_baselines(short, result)
    assert b.failures == {"ruckig_stops": "RuntimeError: no ruckig (test)"}
    assert b.get("toppra").total_time == alone.get("toppra").total_time
    assert b.get("free_states_min_time").total_time == \
        alone.get("free_states_min_time").total_time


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


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_plan_computes_its_baselines_in_one_process(tmp_path, short):
    """``jerklib plan`` with every baseline: no traceback, nothing on stderr, the free_states
    entries written, and no child process that runs jerklib at any moment (sampled)."""
    import time

    _write_case(tmp_path, short)
    proc = subprocess.Popen([sys.executable, "-m", "jerklib", "plan", "case.toml",
                             "--algorithm", "slsqp", "--out", "out"], cwd=tmp_path,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    forks = set()
    while proc.poll() is None:
        forks.update(children(proc.pid, b"jerklib"))
        time.sleep(0.05)
    err = proc.stderr.read()
    assert proc.returncode == 0, err
    assert "Traceback" not in err and not err.strip(), err
    assert not forks, "jerklib plan started a second process"
    b = json.loads((tmp_path / "out" / "baselines.json").read_text())
    assert b["free_states_min_time"]["feasible"] and b["free_states_pareto_front"]["total_time"]
    assert os.path.getsize(tmp_path / "out" / "report.html") > 100_000


def test_a_path_that_stands_still_has_every_baseline(case):
    """Ruckig's segments of a path that does not move last 0 s, below the interval bounds: the
    free_states start from them is clipped into the bounds instead of failing."""
    still = Case(name="still", via_points=np.full((3, 2), 10.0), boundary={},
                 limits=Limits(velocity=case.limits.velocity[:2],
                               acceleration=case.limits.acceleration[:2],
                               jerk=case.limits.jerk[:2]))
    result = plan(settings_with(still, algorithm="slsqp"))
    b = run_baselines(still, result)
    assert not b.failures, b.failures
    lo = still.objective.interval_bounds[0]
    assert b.get("free_states_min_time").total_time == pytest.approx(2 * lo, rel=1e-9)
