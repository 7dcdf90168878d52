"""Wilcoxon rank-sum and Friedman statistics of Experiment 1, against scipy and by hand."""

from __future__ import annotations

import dataclasses

import pytest
from scipy.stats import friedmanchisquare, ranksums

from jerklib.experiments import runner
from jerklib.experiments.config import BenchConfig
from jerklib.experiments.results import PairResult
from jerklib.experiments.statistics import ALPHA, experiment_statistics, mean_ranks
from jerklib.experiments.tables import load_paper_tables


@pytest.fixture(scope="module")
def two():
    """IWOA-PSO and PSO on three functions, 3 runs each."""
    config = BenchConfig(algorithms=("iwoa-pso", "pso"), functions=("F1", "F7", "F21"), runs=3,
                         iters=20, pop=10, seed=3)
    return runner.run_pairs(config, jobs=1)


def test_stats_present_and_sane(two):
    st = experiment_statistics(two, load_paper_tables())
    assert st["reference"] == "iwoa-pso" and st["alpha"] == ALPHA
    assert len(st["ranksums"]) == 3  # pso on 3 functions
    for t in st["ranksums"]:
        assert t["algorithm"] == "pso"
        assert 0.0 <= t["p_value"] <= 1.0
        assert t["outcome"] in "+=-"
        assert (t["outcome"] == "=") == (t["p_value"] >= st["alpha"])
    assert sum(st["wins"]["pso"].values()) == 3
    fr = st["friedman"]
    assert fr["statistic"] is None and "3 algorithms" in fr["note"]
    assert sum(fr["mean_ranks"].values()) == pytest.approx(3.0)  # 1 + 2
    assert set(fr["paper_mean_ranks"]) == {"iwoa-pso", "pso"}
    assert "paper_mean_ranks" not in experiment_statistics(two)["friedman"]


def test_ranksums_against_scipy(two):
    by = {(r.algorithm, r.function): r for r in two}
    for t in experiment_statistics(two)["ranksums"]:
        f = t["function"]
        expect = ranksums(by[("iwoa-pso", f)].finals, by[("pso", f)].finals)
        assert t["p_value"] == pytest.approx(expect.pvalue)
        assert t["statistic"] == pytest.approx(expect.statistic)


def _pair(algorithm, function, finals):
    mean = sum(finals) / len(finals)
    return PairResult(algorithm=algorithm, function=function, mean=mean, std=0.0,
                      best=min(finals), worst=max(finals), median=mean, finals=tuple(finals),
                      curve=(mean,), nfev=1, wall_s=0.0)


def test_outcomes_by_hand():
    """Clearly separated samples: + when the reference is better, - when worse; identical
    constant samples are '=' with p = 1."""
    lo, hi = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5], [5.0, 5.1, 5.2, 5.3, 5.4, 5.5]
    records = [_pair("iwoa-pso", "F1", lo), _pair("iwoa-pso", "F2", hi),
               _pair("iwoa-pso", "F3", [2.0] * 6),
               _pair("pso", "F1", hi), _pair("pso", "F2", lo), _pair("pso", "F3", [2.0] * 6)]
    st = experiment_statistics(records)
    outcome = {t["function"]: t for t in st["ranksums"]}
    assert outcome["F1"]["outcome"] == "+" and outcome["F2"]["outcome"] == "-"
    assert outcome["F3"]["outcome"] == "=" and outcome["F3"]["p_value"] == 1.0
    assert st["wins"]["pso"] == {"+": 1, "=": 1, "-": 1}


def test_friedman_against_scipy():
    means = {"a": [1.0, 2.0, 3.0, 4.0], "b": [2.0, 1.0, 5.0, 6.0], "c": [3.0, 3.0, 4.0, 1.0]}
    records = [_pair(a, f"F{k + 1}", [v, v]) for a, vs in means.items() for k, v in enumerate(vs)]
    fr = experiment_statistics(records)["friedman"]
    expect = friedmanchisquare(*means.values())
    assert fr["statistic"] == pytest.approx(expect.statistic)
    assert fr["p_value"] == pytest.approx(expect.pvalue)
    assert fr["mean_ranks"] == {"a": 1.5, "b": 2.25, "c": 2.25}  # ranks 1212, 2133, 3321


def test_mean_ranks_ties_at_round_off():
    """Means equal to 10 significant digits tie (F16's -1.0316284535 for everyone)."""
    table = {"a": {"F16": -1.03162845348987}, "b": {"F16": -1.03162845348988},
             "c": {"F16": -1.0}}
    assert mean_ranks(table, ["a", "b", "c"], ["F16"]) == {"a": 1.5, "b": 1.5, "c": 3.0}


def test_friedman_with_three_algorithms():
    config = BenchConfig(algorithms=("iwoa-pso", "iwoa", "pso"),
                         functions=("F1", "F9", "F16", "F18"), runs=3, iters=10, pop=8)
    results = runner.run_pairs(config, jobs=1)
    st = experiment_statistics(results, load_paper_tables())
    fr = st["friedman"]
    assert fr["statistic"] >= 0 and 0 <= fr["p_value"] <= 1
    assert sum(fr["mean_ranks"].values()) == pytest.approx(6.0)
    assert all(1.0 <= v <= 3.0 for v in fr["mean_ranks"].values())
    assert len(st["ranksums"]) == 2 * 4
    # the statistics do not look at the paper's cells attached to the records
    plain = [dataclasses.replace(r, paper={}) for r in results]
    assert experiment_statistics(plain, load_paper_tables()) == st
