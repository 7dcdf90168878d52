"""The recording of ``jerklib plan``: three motion trees, the arm, the limits, the convergence."""

from collections import Counter

import pytest
import rerun as rr
from helpers import verify_rrd

from jerklib.baselines import Baselines
from jerklib.baselines.external import toppra_baseline
from jerklib.evaluation import evaluate
from jerklib.outputs.recording import record_plan
from jerklib.planning import plan, settings_with

KINDS = ("position", "velocity", "acceleration", "jerk")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, case):
    case = settings_with(case, iterations=20)
    result = plan(case)
    before = evaluate(case, case.reference_intervals)
    baselines = Baselines(entries={"toppra": toppra_baseline(case)})  # the one recorded
    path = tmp_path_factory.mktemp("rec") / "recording.rrd"
    assert record_plan(path, case, result, before, baselines, rate=50) == path
    return path, case, result, before, baselines


def test_plan_recording_entities_and_counts(recorded):
    path, case, result, before, baselines = recorded
    reader = rr.chunk.RrdReader(path)
    rows = Counter()
    for c in reader.stream():
        if not c.is_static:
            rows[c.entity_path] += c.num_rows
    samples = {
        "unoptimized": before.trajectory.sample(50).t.size,
        "optimized": result.evaluation.trajectory.sample(50).t.size,
    }
    assert samples["unoptimized"] == 30 * 50 + 1
    for name, count in samples.items():
        for j in range(1, case.n_joints + 1):
            for kind in KINDS:
                assert rows[f"/{name}/joints/q{j}/{kind}"] == count, (name, j, kind)
    for j in range(1, case.n_joints + 1):
        for kind in ("velocity", "acceleration", "jerk"):
            assert rows[f"/limits/q{j}/{kind}"] == 2  # once, not per motion
    for name in samples:
        assert rows[f"/{name}/arm/links"] > 100
        assert rows[f"/{name}/arm/trail"] == rows[f"/{name}/arm/links"]
    toppra = [p for p in rows if p.startswith("/toppra/joints/q1/")]
    assert sorted(toppra) == sorted(f"/toppra/joints/q1/{k}" for k in KINDS)
    # TOPP-RA's 1 kHz motion is thinned to about the recording rate
    duration = baselines.get("toppra").total_time
    assert abs(rows["/toppra/joints/q1/velocity"] - duration * 50) < 5
    assert rows["/convergence/best"] == 20


def test_plan_recording_verifies(recorded):
    verify_rrd(recorded[0])
