"""Bench as tasks: blocks, resuming from the task folder, Dask, --dim, sweeps and budgets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from jerklib.cli import main
from jerklib.experiments import runner
from jerklib.experiments.config import BenchConfig, variants

SMALL = ["--algorithms", "gwo,mpa", "--functions", "F1,F7,F21", "--runs", "4", "--iters", "15",
         "--pop", "8", "--seed", "5"]


def numbers(records):
    """Everything in the records except wall times."""
    out = []
    for r in records:
        d = r.to_json() if hasattr(r, "to_json") else dict(r)
        d.pop("wall_s")
        out.append(d)
    return out


def read(out):
    return json.loads((out / "bench.json").read_text())


def test_records_do_not_depend_on_blocks():
    base = BenchConfig(algorithms=("pso", "hho"), functions=("F7", "F9"), runs=5, iters=12,
                       pop=6, seed=2)
    whole = runner.run_pairs(base, jobs=1)
    for block in (1, 2):
        cfg = BenchConfig(**{**base.__dict__, "block": block})
        assert len(runner.tasks(cfg)) == 2 * 2 * -(-5 // block)
        assert numbers(runner.run_pairs(cfg, jobs=1)) == numbers(whole)


def test_bundles_equal_lone_tasks(monkeypatch):
    """Small tasks of one dimension run as one batch with a box per run (F7's noise per run
    included); the records are those of the tasks run one by one, wall times aside."""
    config = BenchConfig(algorithms=("hho", "woa"), functions=("F5", "F7", "F8", "F16", "F17"),
                         runs=3, iters=20, pop=6, seed=4, block=2)
    monkeypatch.setattr(runner, "BUNDLE_VALUES", {"hho": 400, "other": 100})  # hho: 30-D too
    work = runner.bundles(runner.tasks(config))
    assert sorted(len(b) for b in work) == [1] * 6 + [2] * 4 + [3] * 2  # woa: F5, F7, F8 alone
    bundled = runner.run_pairs(config, jobs=1)
    monkeypatch.setattr(runner, "BUNDLE_VALUES", {"other": 0})
    assert max(map(len, runner.bundles(runner.tasks(config)))) == 1
    assert numbers(bundled) == numbers(runner.run_pairs(config, jobs=1))


def test_rerun_reuses_the_stored_tasks(tmp_path, monkeypatch, capsys):
    tasks_dir = tmp_path / "tasks"
    args = ["bench", *SMALL, "--block", "2", "--jobs", "1", "--tasks", str(tasks_dir)]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    stored = sorted(tasks_dir.glob("*.npz"))
    assert len(stored) == 2 * 3 * 2  # algorithms x functions x blocks

    def no_work(task):
        raise AssertionError(f"redone: {task}")

    monkeypatch.setattr(runner, "run_block", no_work)
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    a, b = read(tmp_path / "a"), read(tmp_path / "b")
    assert a["records"] == b["records"]  # wall times too: they are stored with the tasks
    assert b["meta"]["tasks_stored"] == b["meta"]["tasks"] == 12
    # the same with a process pool (nothing left to give it)
    pooled = [a for a in args if a not in ("--jobs", "1")]
    assert main([*pooled, "--jobs", "2", "--out", str(tmp_path / "b2")]) == 0
    assert read(tmp_path / "b2")["records"] == a["records"]
    # an interrupted run keeps what it finished: drop half the files, only those are redone
    for p in stored[::2]:
        p.unlink()
    monkeypatch.undo()
    redone = []
    real = runner.run_block
    monkeypatch.setattr(runner, "run_block", lambda b: redone.extend(b) or real(b))
    assert main([*args, "--out", str(tmp_path / "c")]) == 0
    assert len(redone) == 6 and numbers(read(tmp_path / "c")["records"]) == numbers(a["records"])
    capsys.readouterr()


def test_task_files_depend_on_the_arguments(tmp_path):
    store = runner.TaskStore(tmp_path)
    cfg = BenchConfig(algorithms=("woa",), functions=("F1",), runs=2, iters=3, pop=4)
    t = runner.tasks(cfg)[0]
    other = runner.tasks(BenchConfig(**{**cfg.__dict__, "iters": 4}))[0]
    assert store.path(t) != store.path(other)
    assert store.get(t) is None
    store.put(t, runner.run_block([t])[0])
    got = store.get(t)
    assert got is not None and np.array_equal(got.finals, runner.run_block([t])[0].finals)
    store.path(other).write_bytes(b"not an npz")  # a damaged file is redone, not trusted
    assert store.get(other) is None


def test_dim_sets_the_scalable_functions(tmp_path):
    out = tmp_path / "d"
    assert main(["bench", "--algorithms", "woa", "--functions", "F1,F10,F16", "--runs", "2",
                 "--iters", "5", "--pop", "6", "--dim", "100", "--jobs", "1",
                 "--out", str(out)]) == 0
    recs = {r["function"]: r for r in read(out)["records"]}
    assert recs["F1"]["dim"] == recs["F10"]["dim"] == 100 and recs["F16"]["dim"] == 2
    assert "paper_mean" not in recs["F1"] and "paper_mean" in recs["F16"]
    assert "F1-F13 in 100 dimensions" in (out / "tables.md").read_text()


def test_sweep_variants_and_common_seeds(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text("[sweep]\nk = [0.2, 0.6]\n")
    out = tmp_path / "s"
    assert main(["bench", "--algorithms", "iwoa,woa", "--functions", "F1", "--runs", "2",
                 "--iters", "6", "--pop", "6", "--sweep", "pop=6,8", "--sweep-file", str(sweep),
                 "--jobs", "1", "--out", str(out)]) == 0
    recs = read(out)["records"]
    labels = [(r["algorithm"], r["variant"]) for r in recs]
    assert labels == [("iwoa", {"pop": 6, "k": 0.2}), ("iwoa", {"pop": 6, "k": 0.6}),
                      ("iwoa", {"pop": 8, "k": 0.2}), ("iwoa", {"pop": 8, "k": 0.6}),
                      ("woa", {"pop": 6}), ("woa", {"pop": 8})]
    assert "iwoa pop=8 k=0.6" in (out / "tables.md").read_text()
    plain = runner.run_pairs(BenchConfig(("woa",), ("F1",), runs=2, iters=6, pop=8), jobs=1)[0]
    assert list(plain.finals) == recs[-1]["finals"]  # same seeds whatever the variant
    assert variants(BenchConfig(algorithms=("gwo",), sweep=(("k", (0.1, 0.2)),)), "gwo") == [{}]


def test_budget_is_recorded_with_the_evaluations(tmp_path):
    out = tmp_path / "b"
    assert main(["bench", "--algorithms", "mpa,woa", "--functions", "F21", "--runs", "2",
                 "--iters", "10", "--pop", "6", "--budget", "evaluations", "--jobs", "1",
                 "--out", str(out)]) == 0
    doc = read(out)
    assert doc["config"]["budget"] == "evaluations"
    assert [r["nfev"] for r in doc["records"]] == [66, 66]
    assert "Budget: `evaluations`" in (out / "tables.md").read_text()


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c


def test_two_worker_cluster_gives_the_local_records(tmp_path, cluster, capsys):
    args = ["bench", *SMALL, "--block", "1", "--tasks", str(tmp_path / "t1")]
    assert main([*args, "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path / "dask")]) == 0
    assert main(["bench", *SMALL, "--jobs", "2", "--tasks", str(tmp_path / "t2"),
                 "--out", str(tmp_path / "local")]) == 0
    on_dask, local = read(tmp_path / "dask"), read(tmp_path / "local")
    assert numbers(on_dask["records"]) == numbers(local["records"])
    assert "dask.distributed scheduler" in on_dask["meta"]["executor"]
    assert "(2 workers)" in on_dask["meta"]["executor"]
    assert "--scheduler" in on_dask["meta"]["command"]
    capsys.readouterr()


def test_a_failed_connection_leaves_no_open_client_behind():
    # an unclosed Client's __del__, run by a later garbage collection inside another Client's
    # start, takes distributed's LoopRunner lock a second time and hangs the process
    import gc

    from distributed import Client

    from jerklib.cli.bench import connect
    from jerklib.errors import InputError

    gc.disable()  # only connect's own collection may close it
    try:
        for address in ("not a scheduler", "tcp://127.0.0.1:1"):  # no port; nobody listens
            with pytest.raises(InputError, match="cannot connect"):
                connect(address, 0.5)
        left = [c for c in gc.get_objects() if isinstance(c, Client) and c.status != "closed"]
    finally:
        gc.enable()
    assert not left, f"{len(left)} Client(s) left open"
