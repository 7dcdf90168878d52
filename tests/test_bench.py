"""``jerklib bench`` (Experiment 1): outputs, determinism across --jobs, errors, statistics,
and the transcribed paper tables."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from jerklib.cli import main
from jerklib.experiments import functions, runner

SMALL = ["--algorithms", "iwoa-pso,pso", "--functions", "F1,F7,F21", "--runs", "3",
         "--iters", "20", "--pop", "10", "--seed", "3"]


def _bench(tmp_path, name, *extra):
    out = tmp_path / name
    code = main(["bench", *SMALL, *extra, "--out", str(out)])
    assert code == 0
    doc = json.loads((out / "bench.json").read_text())
    rows = list(csv.DictReader(io.StringIO((out / "bench.csv").read_text())))
    return out, doc, rows


def _numbers(doc):
    """Everything in the records except timings."""
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in doc["records"]]


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return _bench(tmp_path_factory.mktemp("bench"), "one", "--jobs", "1")


def test_small_bench_records(small):
    out, doc, rows = small
    recs = doc["records"]
    assert [(r["algorithm"], r["function"]) for r in recs] == [
        (a, f) for a in ("iwoa-pso", "pso") for f in ("F1", "F7", "F21")]
    assert doc["config"] == {"algorithms": ["iwoa-pso", "pso"], "functions": ["F1", "F7", "F21"],
                             "runs": 3, "iters": 20, "pop": 10, "seed": 3}
    for r in recs:
        finals = np.array(r["finals"])
        assert finals.shape == (3,)
        assert r["mean"] == pytest.approx(finals.mean(), rel=1e-12)
        assert r["std"] == pytest.approx(finals.std(ddof=1), rel=1e-12)
        assert r["best"] == finals.min() and r["worst"] == finals.max()
        assert r["median"] == np.median(finals)
        assert len(r["curve"]) == len(doc["curve_iters"])
        assert doc["curve_iters"][0] == 1 and doc["curve_iters"][-1] == 20
        curve = np.array(r["curve"])
        assert np.all(np.diff(curve) <= 1e-12 * np.abs(curve[:-1]) + 1e-300)  # best-so-far
        assert curve[-1] == pytest.approx(r["mean"], rel=1e-12)
        assert r["nfev"] == 10 * 21
        assert r["wall_s"] >= 0
        f = functions.get(r["function"])
        assert r["best"] >= f.optimum - 1e-9
        # the paper's cells side by side
        assert "paper_mean" in r and "paper_std" in r and "paper_flag" in r
    pso_f21 = next(r for r in recs if r["algorithm"] == "pso" and r["function"] == "F21")
    assert pso_f21["paper_mean"] == -6.8651 and pso_f21["paper_std"] == 3.019644
    ip_f21 = next(r for r in recs if r["algorithm"] == "iwoa-pso" and r["function"] == "F21")
    assert "std_exceeds_bound" in ip_f21["paper_flag"]
    # csv mirrors json
    assert len(rows) == 6
    assert list(rows[0]) == list(runner.CSV_FIELDS)
    for row, r in zip(rows, recs, strict=True):
        assert (row["algorithm"], row["function"]) == (r["algorithm"], r["function"])
        assert float(row["mean"]) == r["mean"] and float(row["std"]) == r["std"]
        assert [float(v) for v in row["finals"].split()] == r["finals"]
    md = (out / "tables.md").read_text()
    assert "### Table 4" in md and "### Table 6" in md and "### Table 5" not in md
    assert "Wilcoxon" in md and "Friedman" in md and "jerklib bench" in md
    assert not list(out.glob(".*.tmp"))


def test_stats_present_and_sane(small):
    st = small[1]["statistics"]
    assert st["reference"] == "iwoa-pso"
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


def test_ranksums_against_scipy(small):
    from scipy.stats import ranksums

    recs = {(r["algorithm"], r["function"]): r for r in small[1]["records"]}
    for t in small[1]["statistics"]["ranksums"]:
        f = t["function"]
        expect = ranksums(recs[("iwoa-pso", f)]["finals"], recs[("pso", f)]["finals"])
        assert t["p_value"] == pytest.approx(expect.pvalue)


def test_jobs_do_not_change_results(small, tmp_path):
    _, doc2, _ = _bench(tmp_path, "two", "--jobs", "2")
    assert _numbers(doc2) == _numbers(small[1])
    assert doc2["statistics"] == small[1]["statistics"]


def test_subset_reproduces_cells(small, tmp_path):
    """Seeds depend on (seed, algorithm, function, run) only, not on the selection."""
    out = tmp_path / "sub"
    args = ["bench", "--algorithms", "pso", "--functions", "F21", "--runs", "3", "--iters", "20",
            "--pop", "10", "--seed", "3", "--jobs", "1", "--out", str(out)]
    assert main(args) == 0
    sub = json.loads((out / "bench.json").read_text())["records"][0]
    full = next(r for r in small[1]["records"] if r["algorithm"] == "pso"
                and r["function"] == "F21")
    assert sub["finals"] == full["finals"]


def test_run_seed_contract():
    """Run r of a pair equals a lone run seeded with SeedSequence([seed, a, k, r])."""
    from jerklib.optimizers import minimize

    res = runner.run_pair("pso", "F16", runs=3, iters=15, pop=8, seed=11)
    f = functions.get("F16")
    for r in range(3):
        lone = minimize(f, f.lower, f.upper, algorithm="pso", pop=8, iters=15,
                        seed=np.random.SeedSequence([11, 3, 16, r]))
        assert lone.fun == res.finals[r]


def test_friedman_with_three_algorithms():
    results = [runner.run_pair(a, f, runs=3, iters=10, pop=8, seed=0)
               for a in ("iwoa-pso", "iwoa", "pso") for f in ("F1", "F9", "F16", "F18")]
    st = runner.statistics(results, runner.load_paper_tables())
    fr = st["friedman"]
    assert fr["statistic"] >= 0 and 0 <= fr["p_value"] <= 1
    assert sum(fr["mean_ranks"].values()) == pytest.approx(6.0)
    assert all(1.0 <= v <= 3.0 for v in fr["mean_ranks"].values())
    assert len(st["ranksums"]) == 2 * 4


@pytest.mark.parametrize(
    "args, message",
    [
        (["--algorithms", "iwoa-pso,nope"], "unknown algorithm(s) nope; valid: iwoa-pso"),
        (["--functions", "F1,F99"], "unknown function(s) F99; valid: F1, F2"),
        (["--runs", "1"], "runs = 1"),
        (["--jobs", "0"], "--jobs 0"),
    ],
)
def test_bad_input_exit_2_and_no_files(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    code = main(["bench", "--iters", "5", *args, "--out", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_failure_mid_run_leaves_no_files(tmp_path, monkeypatch, capsys):
    calls = []
    real = runner.run_pair

    def flaky(*a, **k):
        calls.append(a)
        if len(calls) == 2:
            raise ValueError("simulated failure")
        return real(*a, **k)

    monkeypatch.setattr(runner, "run_pair", flaky)
    out = tmp_path / "out"
    code = main(["bench", *SMALL, "--jobs", "1", "--out", str(out)])
    assert code == 2 and "simulated failure" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())


def test_progress_final_line_when_not_a_tty():
    buf = io.StringIO()
    p = runner.Progress(3, stream=buf)
    for _ in range(3):
        p.step("x")
    p.close()
    assert buf.getvalue().count("\n") == 1 and "3/3 pairs" in buf.getvalue()


# ---------------------------------------------------------------------------------------------
# jerklib/paper/paper_tables.csv


@pytest.fixture(scope="module")
def paper():
    return runner.load_paper_tables()


def test_paper_tables_complete(paper):
    assert len(paper) == 23 * 2 * 7
    for f in functions.NAMES:
        for stat in ("mean", "std"):
            for a in runner.ALGORITHM_ORDER:
                assert (f, stat, a) in paper
    # spot checks against the printed tables
    assert paper[("F1", "mean", "woa")]["value"] == 1.41e-30
    assert paper[("F4", "std", "pso")]["printed"] == "0.32 E-0"
    assert paper[("F8", "std", "iwoa-pso")]["value"] == 123.0
    assert paper[("F18", "mean", "gwo")]["value"] == 3.000028
    assert paper[("F22", "std", "hho")]["value"] == 1.352375


def test_paper_flags(paper):
    for (f, stat, a), c in paper.items():
        opt = functions.get(f).optimum
        if stat == "mean" and opt == 0 and c["value"] < 0:
            assert "negative_mean" in c["flag"], (f, a)
        if stat == "std" and c["value"] < 0:
            assert "negative_std" in c["flag"], (f, a)
        if c["flag"]:
            assert c["note"], (f, stat, a)
    for f in ("F16", "F17", "F18"):
        assert "std_equals_mean" in paper[(f, "std", "gwo")]["flag"]
    for f in ("F19", "F20", "F21", "F22", "F23"):
        assert "negative_std" in paper[(f, "std", "gwo")]["flag"]
    damaged = {("F3", "mean", "iwoa"): 1.04e-253, ("F8", "mean", "pso"): -4840.0,
               ("F23", "mean", "mpa"): -10.5364}
    for key, value in damaged.items():
        assert "extraction" in paper[key]["flag"] and paper[key]["value"] == value
        assert paper[key]["printed"] in ("1.04E253", "-4.84E+-3", "10.5364")


def test_paper_unflagged_cells_are_possible(paper):
    """An unflagged std never exceeds sqrt(20) (mean - minimum), allowing print rounding."""
    for f in functions.NAMES:
        opt = functions.get(f).optimum
        for a in runner.ALGORITHM_ORDER:
            m, s = paper[(f, "mean", a)], paper[(f, "std", a)]
            if s["flag"] or m["flag"]:
                continue
            slack = 0.51 * 10 ** math.floor(math.log10(abs(m["value"]))) if m["value"] else 0
            assert s["value"] <= math.sqrt(20) * (m["value"] - opt + slack) + 1e-300, (f, a)
