"""``jerklib bench`` (Experiment 1) end to end, and the runner: outputs, determinism across
jobs, the seed contract, errors, and workers that end with their parent."""

from __future__ import annotations

import csv
import io
import json
import time

import numpy as np
import pytest

from jerklib.cli import main
from jerklib.cli.progress import Progress
from jerklib.errors import InputError
from jerklib.experiments import config as config_module
from jerklib.experiments import functions, runner, tables
from jerklib.experiments.config import BenchConfig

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
                             "runs": 3, "iters": 20, "pop": 10, "seed": 3, "dim": None,
                             "budget": "iterations", "sweep": [], "block": None}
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
    assert list(rows[0]) == list(tables.CSV_FIELDS)
    for row, r in zip(rows, recs, strict=True):
        assert (row["algorithm"], row["function"]) == (r["algorithm"], r["function"])
        assert float(row["mean"]) == r["mean"] and float(row["std"]) == r["std"]
        assert [float(v) for v in row["finals"].split()] == r["finals"]
    md = (out / "tables.md").read_text()
    assert "### Table 4" in md and "### Table 6" in md and "### Table 5" not in md
    assert "Wilcoxon" in md and "Friedman" in md and "jerklib bench" in md
    assert not list(out.glob(".*.tmp"))


def test_meta_from_the_command_line(small):
    meta = small[1]["meta"]
    assert meta["command"].startswith("jerklib bench --algorithms iwoa-pso,pso")
    assert meta["jobs"] == 1 and meta["numpy"] == np.__version__
    assert meta["git_commit"] is None or len(meta["git_commit"].split("-")[0]) == 40


def test_git_commit_outside_a_checkout(monkeypatch, tmp_path):
    """No git, or not a checkout: ``None``, never an error."""
    from jerklib.cli import bench as cli_bench

    monkeypatch.setenv("PATH", str(tmp_path))  # no git executable
    assert cli_bench.git_commit() is None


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

    res = runner.run_pairs(BenchConfig(("pso",), ("F16",), runs=3, iters=15, pop=8, seed=11),
                           jobs=1)[0]
    f = functions.get("F16")
    for r in range(3):
        lone = minimize(f, f.lower, f.upper, algorithm="pso", pop=8, iters=15,
                        seed=np.random.SeedSequence([11, 3, 16, r]))
        assert lone.fun == res.finals[r]



@pytest.mark.parametrize("function", ["F7", "F10", "F21"])
def test_batched_hho_equals_lone_runs(function):
    """HHO's batch (ragged asks, a dive's Z evaluated with its Y) equals each run alone bit for
    bit, F7 included: its noise is the lone run's, drawn from the run's noise generator."""
    from jerklib.optimizers import minimize

    task = runner.Task("hho", function, (), 0, 4, 40, 9, 5, None, "iterations")
    block, k = runner.run_block([task])[0], int(function[1:])
    for r in range(4):
        rng = np.random.default_rng(np.random.SeedSequence([5, 6, k, r], spawn_key=(7,)))
        f = functions.get(function, rng=rng)
        lone = minimize(f, f.lower, f.upper, algorithm="hho", pop=9, iters=40,
                        seed=np.random.SeedSequence([5, 6, k, r]))
        assert lone.fun == block.finals[r] and (r > 0 or lone.nfev == block.nfev)
        assert np.array_equal(lone.history[np.array(config_module.curve_iterations(40)) - 1],
                              block.curves[r])

def test_run_experiment_result():
    config = BenchConfig(algorithms=("pso", "woa"), functions=("F9", "F1"), runs=2, iters=5,
                         pop=6)
    result = runner.run_experiment(config, jobs=1, meta={"command": "test"})
    assert [(r.algorithm, r.function) for r in result.records] == [
        ("pso", "F9"), ("pso", "F1"), ("woa", "F9"), ("woa", "F1")]
    assert all(r.paper for r in result.records)
    assert result.meta["command"] == "test" and result.meta["jobs"] == 1
    assert result.statistics["reference"] == "pso"
    assert result.to_markdown().startswith("Command: `test`")


@pytest.mark.parametrize(
    "args, message",
    [
        (["--algorithms", "iwoa-pso,nope"], "algorithms has unknown name(s) nope; valid: iwoa-pso"),
        (["--functions", "F1,F99"], "functions has unknown name(s) F99; valid: F1, F2"),
        (["--functions", "F1,F1"], "functions lists F1 more than once"),
        (["--functions", ","], "functions is empty"),
        (["--runs", "1"], "runs = 1"),
        (["--jobs", "0"], "argument --jobs: must be a positive integer"),
    ],
)
def test_bad_input_exit_2_and_no_files(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    code = main(["bench", "--iters", "5", *args, "--out", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_output_folder_is_a_file(tmp_path, capsys):
    out = tmp_path / "taken"
    out.write_text("x")
    assert main(["bench", *SMALL, "--jobs", "1", "--out", str(out)]) == 2
    assert f"output folder {out} exists and is not a directory" in capsys.readouterr().err


@pytest.mark.parametrize("config, field", [
    (BenchConfig(algorithms=()), "algorithms is empty"),
    (BenchConfig(runs=1), "runs = 1"),
    (BenchConfig(iters=0), "iters = 0"),
    (BenchConfig(pop=1), "pop = 1"),
    (BenchConfig(seed=-1), "seed = -1"),
])
def test_library_messages_name_fields(config, field):
    with pytest.raises(InputError, match=field.replace("(", r"\(")) as info:
        runner.run_pairs(config, jobs=1)
    assert "--" not in str(info.value)


def test_bad_jobs():
    with pytest.raises(InputError, match="jobs = 0"):
        runner.run_pairs(BenchConfig(functions=("F1",), runs=2, iters=1), jobs=0)


def test_failure_mid_run_leaves_no_files(tmp_path, monkeypatch, capsys):
    calls = []
    real = runner.run_block

    def flaky(*a, **k):
        calls.append(a)
        if len(calls) == 2:
            raise ValueError("simulated failure")
        return real(*a, **k)

    monkeypatch.setattr(runner, "run_block", flaky)
    out = tmp_path / "out"
    code = main(["bench", *SMALL, "--jobs", "1", "--out", str(out)])
    assert code == 2 and "simulated failure" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())


def test_progress_final_line_when_not_a_tty():
    buf = io.StringIO()
    p = Progress(3, stream=buf)
    for _ in range(3):
        p.step("x")
    time.sleep(0.2)
    elapsed = p.close()
    assert buf.getvalue().count("\n") == 1 and "3/3 pairs in" in buf.getvalue()
    assert elapsed >= 0.2 and f"in {elapsed:.1f} s" in buf.getvalue()  # timed off a terminal too


@pytest.mark.parametrize("args, message", [
    (["--pop", "100000000"], r"pop = 100000000 exceeds the cap of 1000000 (jerklib.input_caps"),
    (["--runs", "1000000000"], r"runs = 1000000000 exceeds the cap of 10000 "),
    (["--iters", "1000000000000"], r"iters = 1000000000000 exceeds the cap of 10000000"),
    (["--runs", "10000", "--pop", "10000", "--functions", "F1"],
     "runs = 10000 x pop = 10000 x 30 variables over iters = 5 needs about"),
    (["--runs", "2", "--iters", "9000000", "--pop", "1000000", "--functions", "F16"],
     "needs about"),
    (["--seed", "99999999999999999999"], "seed = 99999999999999999999 exceeds the cap"),
    (["--functions", "f1"], "functions has unknown name(s) f1; valid: F1"),
    (["--algorithms", "WOA"], "algorithms has unknown name(s) WOA"),
])
def test_bench_extremes_refused_in_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    t0 = time.perf_counter()
    assert main(["bench", "--iters", "5", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists() and time.perf_counter() - t0 < 10


def test_parallel_pairs_memory_is_estimated(monkeypatch):
    from jerklib import input_caps

    config = BenchConfig(functions=("F1", "F2"), runs=2, iters=5, pop=4)
    one = config_module.pair_bytes(config)
    monkeypatch.setattr(input_caps, "MEMORY_CAP", int(1.5 * one))
    config_module.validate(config)  # one pair fits
    with pytest.raises(InputError, match=r"^jobs = 2 x 2 pair\(s\) at once"):
        runner.run_pairs(config, jobs=2)
