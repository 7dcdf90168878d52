import json

import numpy as np
import pytest
from helpers import PAPER_CASE

from jerklib.case import parse_case
from jerklib.cli import main
from jerklib.experiments.compare import compare
from jerklib.planning import plan, settings_with


def test_iwoa_pso_quality_over_20_seeds(case, reference):
    """Section IV.B settings: within 0.5% of the exact optimum on >= 18 of 20 seeds."""
    gaps, feasible = [], []
    for seed in range(20):
        r = plan(settings_with(case, seed=seed))
        gaps.append((r.objective_value - reference.objective) / reference.objective)
        feasible.append(r.feasible and r.evaluation.feasible)
    assert all(feasible)
    assert sum(g <= 0.005 for g in gaps) >= 18
    assert min(gaps) > -1e-6  # nobody beats the exact optimum


def test_plan_is_reproducible(case):
    a, b = plan(case), plan(case)
    assert np.array_equal(a.evaluation.intervals, b.evaluation.intervals)
    assert np.array_equal(a.optimizer.history, b.optimizer.history)
    assert len(a.optimizer.history) == case.optimizer.iterations
    assert a.optimizer.nfev == case.optimizer.population * (case.optimizer.iterations + 1)


def random_case(rng):
    N = int(rng.integers(1, 8))
    n1 = int(rng.integers(2, 11))
    P = rng.uniform(-90, 90, (n1, N))
    data = {
        "path": {"via_points": P.tolist()},
        "limits": {"velocity": rng.uniform(50, 150, N).tolist(),
                   "acceleration": rng.uniform(40, 80, N).tolist(),
                   "jerk": rng.uniform(50, 80, N).tolist()},
        "objective": {"interval_bounds": [0.1, 20.0]},
        "optimizer": {"iterations": 40, "seed": int(rng.integers(0, 1000))},
    }
    if rng.random() < 0.5:
        data["robot"] = {"a": rng.uniform(0, 300, N).tolist(),
                         "alpha": rng.choice([-90, 0, 90], N).tolist(),
                         "d": rng.uniform(0, 300, N).tolist()}
    return parse_case(data)


@pytest.mark.parametrize("seed", range(12))
def test_random_cases_plan_feasible(seed):
    case = random_case(np.random.default_rng(seed))
    r = plan(case)
    assert r.feasible
    # independent exact check on the returned trajectory
    m = r.evaluation.trajectory.metrics()
    assert np.all(m.max_velocity <= case.limits.velocity * (1 + 1e-12))
    assert np.all(m.max_acceleration <= case.limits.acceleration * (1 + 1e-12))
    assert np.all(m.max_jerk <= case.limits.jerk * (1 + 1e-12))


def test_infeasible_within_bounds_exit_3(tmp_path, capsys):
    text = PAPER_CASE.read_text().replace("elastic = 0.3", "elastic = 0.3\ninterval_bounds = [0.1, 1.0]")
    path = tmp_path / "tight.toml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["plan", str(path), "--no-baselines", "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "cannot be met within interval_bounds [0.1, 1] s" in err and "joint" in err
    assert err.count("\n") == 1
    result = json.loads((out / "result.json").read_text())
    assert result["feasible"] is False
    assert not (out / "report.html").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--kt", "1.5"], "--kt"),
        (["--kt", "nan"], "--kt"),
        (["--algorithm", "nope"], "unknown algorithm 'nope'; valid: iwoa-pso"),
        (["--pop", "0"], "argument --pop: must be a positive integer"),
        (["--iters", "-3"], "argument --iters: must be a positive integer"),
        (["--pop", "7"], "odd"),
        (["--elastic", "0"], "--elastic"),
        (["--seed", "-1"], "--seed"),
    ],
)
def test_plan_bad_arguments_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / "o"
    assert main(["plan", str(PAPER_CASE), *args, "--no-baselines", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_compare_small(case, reference, tmp_path):
    res = compare(case, runs=3, algorithms=["iwoa-pso", "pso"], reference=reference)
    assert [r["algorithm"] for r in res["algorithms"]] == ["iwoa-pso", "pso"]
    for r in res["algorithms"]:
        assert len(r["final"]) == 3 and r["best"] >= reference.objective - 1e-6
        assert 0 <= r["feasible_fraction"] <= 1
    out = tmp_path / "cmp"
    assert main(["compare", str(PAPER_CASE), "--runs", "2", "--algorithms", "gwo,hho",
                 "--out", str(out)]) == 0
    rows = (out / "compare.csv").read_text().splitlines()
    assert rows[0].startswith("algorithm,mean,std,best") and len(rows) == 3
    assert main(["compare", str(PAPER_CASE), "--algorithms", "gwo,x", "--out",
                 str(tmp_path / "bad")]) == 2
