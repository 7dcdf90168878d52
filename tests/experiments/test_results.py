"""Experiment 1's result types: frozen, and ExperimentResult read back from bench.json."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest
from helpers import ROOT

from jerklib.errors import InputError
from jerklib.experiments import runner, tables
from jerklib.experiments.config import BenchConfig
from jerklib.experiments.results import ExperimentResult, PairResult, attach_paper
from jerklib.experiments.tables import load_paper_tables

BENCH_JSON = ROOT / "data" / "bench" / "bench.json"


@pytest.fixture(scope="module")
def cached():
    return ExperimentResult.read(BENCH_JSON)


@pytest.fixture(scope="module")
def doc():
    return json.loads(BENCH_JSON.read_text(encoding="utf-8"))


def test_read_round_trips(cached, doc):
    assert isinstance(cached.config, BenchConfig) and cached.config.runs == 20
    assert len(cached.records) == 7 * 23 and isinstance(cached.records[0], PairResult)
    out = cached.to_json()
    assert out["records"] == doc["records"]
    assert out["statistics"] == doc["statistics"]
    assert out == doc  # config, seeding, curve_iters and meta too
    assert json.dumps(out, indent=2) + "\n" == BENCH_JSON.read_text(encoding="utf-8")


def test_read_recomputes_the_statistics(cached, doc):
    """The statistics stored in bench.json are those of its records."""
    from jerklib.experiments.statistics import experiment_statistics

    assert experiment_statistics(cached.records, load_paper_tables()) == doc["statistics"]


def test_pair_result_is_frozen(cached):
    r = cached.records[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.mean = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.paper = {}
    assert isinstance(r.finals, tuple) and isinstance(r.curve, tuple)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cached.records = ()


def test_attach_paper_returns_new_objects():
    r = runner.run_pairs(BenchConfig(("pso",), ("F21",), runs=2, iters=3, pop=5), jobs=1)[0]
    assert r.paper == {}
    (with_paper,) = attach_paper([r], load_paper_tables())
    assert r.paper == {} and with_paper is not r
    assert with_paper.paper["paper_mean"] == -6.8651 and with_paper.paper["paper_flag"] == ""
    assert dataclasses.replace(with_paper, paper={}) == r
    (none,) = attach_paper([r], {})
    assert none.paper == {}


def test_non_finite_numbers_round_trip_as_null():
    r = PairResult(algorithm="pso", function="F1", mean=math.inf, std=math.nan, best=0.0,
                   worst=math.inf, median=1.0, finals=(0.0, math.inf), curve=(math.nan,),
                   nfev=3, wall_s=0.1)
    d = r.to_json()
    assert d["mean"] is None and d["finals"] == [0.0, None] and d["curve"] == [None]
    json.dumps(d, allow_nan=False)
    back = PairResult.from_json(d)
    assert math.isnan(back.mean) and back.finals[0] == 0.0 and math.isnan(back.finals[1])
    assert back.to_json() == d


def test_write_then_read(tmp_path):
    config = BenchConfig(algorithms=("woa", "pso"), functions=("F1", "F16"), runs=2, iters=4,
                         pop=5)
    result = runner.run_experiment(config, jobs=1)
    result.write(tmp_path / "out")
    back = ExperimentResult.read(tmp_path / "out" / "bench.json")
    assert back.to_json() == result.to_json()
    csv_text = tables.to_csv(back.records, back.statistics)
    assert (tmp_path / "out" / "bench.csv").read_text() == csv_text
    assert (tmp_path / "out" / "tables.md").read_text() == back.to_markdown()


@pytest.mark.parametrize("doc, message", [
    ({}, "no 'config' entry"),
    ({"config": {}, "records": [], "statistics": {}}, "config has no 'algorithms' entry"),
    ({"config": {"algorithms": [], "functions": [], "runs": 2, "iters": 1, "pop": 2, "seed": 0},
      "records": [{"algorithm": "pso"}], "statistics": {}}, "a record has no 'function' entry"),
])
def test_from_json_errors_name_the_entry(doc, message):
    with pytest.raises(InputError, match=message):
        ExperimentResult.from_json(doc)


def test_read_not_json(tmp_path):
    bad = tmp_path / "bench.json"
    bad.write_text("{")
    with pytest.raises(InputError, match="is not valid JSON"):
        ExperimentResult.read(bad)


def test_write_into_a_file_fails(tmp_path, cached):
    taken = tmp_path / "taken"
    taken.write_text("")
    with pytest.raises(InputError, match="output folder .* exists and is not a directory"):
        cached.write(taken)
