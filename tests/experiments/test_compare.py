"""``compare``: the optimizers on a case; a frozen result and one-line input errors."""

from __future__ import annotations

import dataclasses
import json

import pytest
from conftest import PAPER_CASE

from jerklib.cli import main
from jerklib.errors import InputError
from jerklib.experiments.compare import CompareRecord, CompareResult, compare


@pytest.fixture(scope="module")
def small(case, reference):
    return compare(case, runs=2, algorithms=["pso", "gwo"], reference=reference)


def test_result_is_frozen_and_serialises(small, reference):
    assert isinstance(small, CompareResult) and all(
        isinstance(r, CompareRecord) for r in small.records)
    with pytest.raises(dataclasses.FrozenInstanceError):
        small.runs = 3
    with pytest.raises(dataclasses.FrozenInstanceError):
        small.records[0].mean = 0.0
    d = small.to_dict()
    assert list(d) == ["case", "reference_optimum", "runs", "population", "iterations", "seeds",
                       "algorithms"]
    assert [r["algorithm"] for r in d["algorithms"]] == ["pso", "gwo"]
    assert d["seeds"] == [0, 1] and d["reference_optimum"] == reference.to_dict()
    json.dumps(d, allow_nan=False)
    for r in small.records:
        assert len(r.final) == len(r.total_time) == 2
        assert r.best >= reference.objective - 1e-6 and 0 <= r.feasible_fraction <= 1
        assert r.gap_best_percent == pytest.approx(
            100 * (r.best - reference.objective) / reference.objective)


@pytest.mark.parametrize("algorithms, message", [
    ([], "algorithms is empty; valid: iwoa-pso, iwoa"),
    (["pso", "pso"], "algorithms lists pso more than once"),
    (["pso", "x", "y"], "algorithms has unknown name(s) x, y; valid: iwoa-pso"),
])
def test_algorithms_validated(case, reference, algorithms, message):
    with pytest.raises(InputError) as info:
        compare(case, runs=2, algorithms=algorithms, reference=reference)
    assert message in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("runs", [0, -1, 1.5, True])
def test_runs_validated(case, reference, runs):
    with pytest.raises(InputError, match="runs must be a positive integer"):
        compare(case, runs=runs, reference=reference)


def test_cli_bad_algorithms(tmp_path, capsys):
    out = tmp_path / "bad"
    assert main(["compare", str(PAPER_CASE), "--algorithms", "gwo,gwo", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "algorithms lists gwo more than once" in err and err.count("\n") == 1
    assert not out.exists()
